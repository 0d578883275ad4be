#include "reporting/analyze_job.hpp"

#include <cctype>
#include <filesystem>
#include <optional>
#include <set>

#include "analysis/deviation.hpp"
#include "analysis/limits.hpp"
#include "analysis/metrics_json.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json_reader.hpp"
#include "core/track_crossings.hpp"
#include "core/track_json.hpp"

namespace magnav {

std::string name_slug(const std::string& name) {
  std::string s;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!s.empty() && s.back() != '-') {
      s += '-';
    }
  }
  while (!s.empty() && s.back() == '-') s.pop_back();
  return s.empty() ? "run" : s;
}

namespace {

// "logs/run.1.csv" -> "run.1": the file name without its last extension.
std::string file_stem(const std::string& path) {
  const std::string base = std::filesystem::path(path).filename().string();
  const auto dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

// What the run left out, and how it was weighted and projected: lines for `progress`.
void note_aligned(const std::string& log, const AlignedRun& a,
                  const std::function<void(const std::string&)>& progress) {
  const OutsideCounts& o = a.outside;
  std::string left_out;
  const auto note = [&](std::size_t n, const char* what) {
    if (n > 0) left_out += (left_out.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  note(o.before_start, "behind the start");
  note(o.after_end, "past the end");
  note(o.off_line, "off the line");
  note(o.against_heading, "against the line's heading");
  note(o.no_position, "without a position");
  note(o.too_fast, "farther along the line than `max_speed_mm_s` allows");
  if (!left_out.empty()) progress(log + ": samples not on the track, left out: " + left_out);
  if (a.weighting == Weighting::distance) progress(log + ": no clock (t_s): weighted by the distance travelled");
  if (a.projection.off_perpendicular > 0) {
    progress(log + ": warning: " + std::to_string(a.projection.off_perpendicular) +
             " samples' offsets are not square to the line (a projection fault: please report it with the log)");
  }
}

// The track's notes, and where its line crosses itself (there the nearest point is
// ambiguous: the alignment goes by the robot's progress along the line).
void note_track(const std::string& source, const Track& track,
                const std::function<void(const std::string&)>& progress) {
  for (const std::string& note : track.load_notes) progress("warning: " + note);
  for (const TrackCrossing& c : find_track_crossings(track)) {
    progress(source + format(": note: the line crosses itself at (%.0f, %.0f) mm, s = %.0f and %.0f mm: samples "
                             "there are placed by the robot's progress along the line",
                             c.at.x_mm, c.at.y_mm, c.s_first_mm, c.s_second_mm));
  }
}

// Each run's folder: job.out for one run, job.out/<slug of its name> for several.
std::vector<std::string> run_dirs(const AnalyzeJob& job, const std::vector<std::string>& names) {
  std::vector<std::string> dirs;
  std::set<std::string> used;
  for (const std::string& name : names) {
    std::string dir = job.out;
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

// Every file but deviation.csv.
void write_run_files(const AnalyzeJob& job, const AnalyzeResult& r) {
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const nlohmann::json j = metrics_to_json(r.runs[i], {r.names[i], job.logs[i], job.track});
    write_file_atomically(r.dirs[i] + "/metrics.json", j.dump(2) + "\n");
    write_file_atomically(r.dirs[i] + "/regions.md", regions_to_markdown(r.runs[i]));
    write_file_atomically(r.dirs[i] + "/regions.csv", regions_to_csv(r.runs[i]));
  }
  write_file_atomically(job.out + "/table1.md", table_to_markdown(r.table));
  write_file_atomically(job.out + "/table1.csv", table_to_csv(r.table));
  write_file_atomically(job.out + "/table1.tex", table_to_latex(r.table));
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
  if (!job.out.empty()) r.dirs = run_dirs(job, r.names);
  r.track = load_track_file(job.track, job.segments, job.course);
  if (progress) note_track(job.track, r.track, progress);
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
    if (progress) note_aligned(job.logs[i], a.aligned, progress);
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
  if (!job.out.empty()) write_run_files(job, r);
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
