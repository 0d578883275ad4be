#include "reporting/analyze_job.hpp"

#include <filesystem>
#include <optional>
#include <set>

#include "analysis/deviation.hpp"
#include "analysis/limits.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json_reader.hpp"
#include "core/track_file.hpp"
#include "reporting/run_files.hpp"
#include "reporting/run_notes.hpp"

namespace magnav {

namespace {

// "logs/run.1.csv" -> "run.1": the file name without its last extension.
std::string file_stem(const std::string& path) {
  const std::string base = std::filesystem::path(path).filename().string();
  const auto dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

// Each run's folder: `out` for one run, out/<slug of its name> for several (-2, -3, ...
// where two names make one slug).
std::vector<std::string> run_dirs(const std::string& out, const std::vector<std::string>& names) {
  std::vector<std::string> dirs;
  std::set<std::string> used;
  for (const std::string& name : names) {
    std::string dir = out;
    if (names.size() > 1) {
      std::string s = name_slug(name);
      for (int k = 2; used.contains(s); ++k) s = name_slug(name) + "-" + std::to_string(k);
      used.insert(s);
      dir += "/" + s;
    }
    dirs.push_back(dir);
  }
  return dirs;
}

}  // namespace

AnalyzeResult run_analyze_job(const AnalyzeJob& job, const std::function<void(const std::string&)>& progress,
                              const RefuseAligned& refuse) {
  if (!job.names.empty() && job.names.size() != job.logs.size()) {
    throw InputError("`name` given " + counted(static_cast<long long>(job.names.size()), "time") + " for " +
                     counted(static_cast<long long>(job.logs.size()), "log") + ": give one name per log, or none");
  }
  if (!job.channels.empty() && job.channels.size() != job.logs.size()) {
    throw InputError("`channel` given " + counted(static_cast<long long>(job.channels.size()), "time") + " for " +
                     counted(static_cast<long long>(job.logs.size()), "log") +
                     ": give one for all logs, or one per log");
  }
  AnalyzeResult r;
  for (std::size_t i = 0; i < job.logs.size(); ++i)
    r.names.push_back(job.names.empty() ? file_stem(job.logs[i]) : job.names[i]);
  if (!job.out.empty()) r.dirs = run_dirs(job.out, r.names);
  r.track = load_track_file(job.track, job.segments, job.course);
  if (progress) {
    for (const std::string& line : track_notes(job.track, r.track)) progress(line);
  }
  std::vector<AnalysisInput> inputs;
  std::vector<AnalysisOptions> options;
  for (std::size_t i = 0; i < job.logs.size(); ++i) {
    inputs.push_back(AnalysisInput::file(job.logs[i]));
    options.push_back(job.options);
    if (!job.channels.empty()) options.back().align.channel = job.channels[i];
  }
  // Every log is aligned before any is scored, so a log refused (by the analysis or by
  // `refuse`) leaves no file. Each run's deviation.csv is then written on its own threads
  // while its metrics are computed: both only read the aligned run, and the two fill each
  // other's idle time (measured in bench/README.md's history).
  AnalysisHooks hooks;
  if (progress) hooks.reading = [&](std::size_t i) { progress(job.logs[i]); };
  hooks.aligned = [&](std::size_t i, const AnalysedRun& a) {
    if (progress) {
      for (const std::string& line : aligned_notes(job.logs[i], a.aligned)) progress(line);
    }
    if (refuse) refuse(i, a.aligned);
  };
  if (!job.out.empty()) {
    hooks.beside_scoring = [&](std::size_t i, const AnalysedRun& a) {
      write_deviation_csv(r.dirs[i] + "/deviation.csv", a.aligned, a.scored_along, job.options.parallelism);
    };
  }
  for (AnalysedRun& a : analyze_runs(inputs, r.track, options, hooks)) {
    r.runs.push_back(std::move(a.metrics));
    r.aligned.push_back(std::move(a.aligned));
    r.scored_along.push_back(std::move(a.scored_along));
  }
  r.table = build_results_table(r.runs, r.names, r.track);
  if (!job.out.empty()) {
    std::vector<RunInputs> named;
    for (std::size_t i = 0; i < r.runs.size(); ++i) named.push_back({r.names[i], job.logs[i], job.track});
    write_run_files(job.out, r.dirs, r.runs, named, r.table);
  }
  return r;
}

CheckReport check_metrics(const nlohmann::json& metrics, const std::string& metrics_name,
                          const nlohmann::json* limits_doc, const std::string& limits_name,
                          const nlohmann::json* baseline, const std::string& baseline_name, double max_regression_pct) {
  if (!metrics.is_object()) throw InputError(metrics_name + ": expected a metrics object");
  CheckReport r;
  r.metrics_file = metrics_name;
  r.max_regression_pct = max_regression_pct;
  std::vector<Limit> limits;
  if (limits_doc) {
    r.limits_file = limits_name;
    limits = limits_from_json(*limits_doc, limits_name);
    r.limits = evaluate_limits(metrics, limits, limits_name);
  }
  if (baseline) {
    if (!baseline->is_object()) throw InputError(baseline_name + ": expected a metrics object");
    r.baseline_file = baseline_name;
    r.regressions = compare_with_baseline(metrics, *baseline, max_regression_pct, limits);
  }
  return r;
}

CheckReport evaluate_check_job(const CheckJob& job) {
  if (job.limits.empty() && job.baseline.empty())
    throw InputError("check: give `limits` LIMITS.json, `baseline` METRICS.json or both");
  const nlohmann::json metrics = parse_json_file(job.metrics);
  const std::optional<nlohmann::json> limits =
      job.limits.empty() ? std::nullopt : std::optional(parse_json_file(job.limits));
  const std::optional<nlohmann::json> baseline =
      job.baseline.empty() ? std::nullopt : std::optional(parse_json_file(job.baseline));
  return check_metrics(metrics, job.metrics, limits ? &*limits : nullptr, job.limits, baseline ? &*baseline : nullptr,
                       job.baseline, job.max_regression_pct);
}

CheckReport run_check_job(const CheckJob& job) {
  const CheckReport r = evaluate_check_job(job);
  if (!job.junit.empty()) write_file_atomically(job.junit, check_report_junit(r));
  if (!job.markdown.empty()) write_file_atomically(job.markdown, check_report_markdown(r));
  return r;
}

}  // namespace magnav
