#include "analysis/analyze_job.hpp"

#include <cctype>
#include <filesystem>
#include <set>

#include "analysis/deviation.hpp"
#include "analysis/limits.hpp"
#include "analysis/metrics_json.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_reader.hpp"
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

}  // namespace

AnalyzeResult analyze_logs(const AnalyzeJob& job, const std::function<void(const std::string&)>& progress) {
  if (!job.names.empty() && job.names.size() != job.logs.size()) {
    throw InputError("--name given " + std::to_string(job.names.size()) + " times for " + std::to_string(job.logs.size()) +
                     " logs: give one name per log, or none");
  }
  AnalyzeResult r;
  r.track = load_track_file(job.track);
  if (r.track.branches.empty() && (job.options.route.planned || job.options.route.end_tag > 0)) {
    throw InputError(job.track + ": --route and --route-end-tag are for tracks with junctions; this one has none");
  }
  for (std::size_t i = 0; i < job.logs.size(); ++i) {
    if (progress) progress(job.logs[i]);
    AnalysedRun a = analyze_telemetry_file(job.logs[i], r.track, job.options);
    if (progress) {
      const OutsideCounts& o = a.metrics.outside;
      std::string left_out;
      const auto note = [&](std::size_t n, const char* what) {
        if (n > 0) left_out += (left_out.empty() ? "" : ", ") + std::to_string(n) + " " + what;
      };
      note(o.before_start, "behind the start");
      note(o.after_end, "past the end");
      note(o.off_line, "off the line");
      note(o.against_heading, "against the line's heading");
      note(o.no_position, "without a position");
      if (!left_out.empty()) progress(job.logs[i] + ": samples not on the track, left out: " + left_out);
    }
    r.runs.push_back(std::move(a.metrics));
    r.aligned.push_back(std::move(a.aligned));
    r.scored_along.push_back(std::move(a.scored_along));
    r.names.push_back(job.names.empty() ? file_stem(job.logs[i]) : job.names[i]);
  }
  r.table = build_results_table(r.runs, r.names, r.track);
  return r;
}

void write_analysis(const AnalyzeJob& job, AnalyzeResult& r) {
  std::set<std::string> used;
  r.dirs.clear();
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    std::string dir = job.out;
    if (r.runs.size() > 1) {
      std::string s = name_slug(r.names[i]);
      for (int k = 2; used.contains(s); ++k) s = name_slug(r.names[i]) + "-" + std::to_string(k);
      used.insert(s);
      dir += "/" + s;
    }
    r.dirs.push_back(dir);
    const nlohmann::json j = metrics_to_json(r.runs[i], {r.names[i], job.logs[i], job.track});
    write_file_atomically(dir + "/metrics.json", j.dump(2) + "\n");
    write_file_atomically(dir + "/regions.md", regions_to_markdown(r.runs[i]));
    write_file_atomically(dir + "/regions.csv", regions_to_csv(r.runs[i]));
    write_deviation_csv(dir + "/deviation.csv", r.aligned[i], r.scored_along[i]);
  }
  write_file_atomically(job.out + "/table1.md", table_to_markdown(r.table));
  write_file_atomically(job.out + "/table1.csv", table_to_csv(r.table));
  write_file_atomically(job.out + "/table1.tex", table_to_latex(r.table));
}

AnalyzeResult run_analyze_job(const AnalyzeJob& job, const std::function<void(const std::string&)>& progress) {
  AnalyzeResult r = analyze_logs(job, progress);
  if (!job.out.empty()) write_analysis(job, r);
  return r;
}

CheckReport run_check_job(const CheckJob& job) {
  if (job.limits.empty() && job.baseline.empty()) throw InputError("check: give --limits LIMITS.json, --baseline METRICS.json or both");
  const nlohmann::json metrics = parse_json_file(job.metrics);
  if (!metrics.is_object()) throw InputError(job.metrics + ": expected a metrics object");
  CheckReport r;
  r.metrics_file = job.metrics;
  r.limits_file = job.limits;
  r.baseline_file = job.baseline;
  r.max_regression_pct = job.max_regression_pct;
  std::vector<Limit> limits;
  if (!job.limits.empty()) {
    limits = limits_from_json(parse_json_file(job.limits), job.limits);
    r.limits = evaluate_limits(metrics, limits, job.limits);
  }
  if (!job.baseline.empty()) {
    const nlohmann::json baseline = parse_json_file(job.baseline);
    if (!baseline.is_object()) throw InputError(job.baseline + ": expected a metrics object");
    r.regressions = compare_with_baseline(metrics, baseline, job.max_regression_pct, limits);
  }
  if (!job.junit.empty()) write_file_atomically(job.junit, check_report_junit(r));
  if (!job.markdown.empty()) write_file_atomically(job.markdown, check_report_markdown(r));
  return r;
}

}  // namespace magnav
