#include "reporting/analyze_job.hpp"

#include <cctype>
#include <filesystem>
#include <future>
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

// Every log read and aligned, nothing scored yet, so that a log the analysis refuses is
// refused before anything is written: `progress` hears each log's name before it is read
// and a line on the samples it left out. Names and the track filled in r.
std::vector<AnalysedRun> align_logs(const AnalyzeJob& job, AnalyzeResult& r,
                                    const std::function<void(const std::string&)>& progress) {
  if (!job.names.empty() && job.names.size() != job.logs.size()) {
    throw InputError("`name` given " + counted(static_cast<long long>(job.names.size()), "time") + " for " +
                     counted(static_cast<long long>(job.logs.size()), "log") + ": give one name per log, or none");
  }
  if (!job.channels.empty() && job.channels.size() != job.logs.size()) {
    throw InputError("`channel` given " + counted(static_cast<long long>(job.channels.size()), "time") + " for " +
                     counted(static_cast<long long>(job.logs.size()), "log") +
                     ": give one for all logs, or one per log");
  }
  r.track = load_track_file(job.track, job.segments, job.course);
  if (progress) {
    for (const std::string& note : r.track.load_notes) progress("warning: " + note);
    // Where the line crosses itself the nearest point is ambiguous: the alignment goes by
    // the robot's progress along the line there.
    for (const TrackCrossing& c : find_track_crossings(r.track)) {
      progress(job.track +
               format(": note: the line crosses itself at (%.0f, %.0f) mm, s = %.0f and %.0f mm: samples there "
                      "are placed by the robot's progress along the line",
                      c.at.x_mm, c.at.y_mm, c.s_first_mm, c.s_second_mm));
    }
  }
  refuse_route_without_junctions(r.track, job.options.route, job.track);
  std::vector<AnalysedRun> runs;
  for (std::size_t i = 0; i < job.logs.size(); ++i) {
    if (progress) progress(job.logs[i]);
    AnalysisOptions options = job.options;
    if (!job.channels.empty()) options.align.channel = job.channels[i];
    runs.push_back(analyze_run(AnalysisInput::file(job.logs[i]), r.track, options, AnalysisStage::aligned));
    if (progress) {
      const OutsideCounts& o = runs.back().aligned.outside;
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
      if (!left_out.empty()) progress(job.logs[i] + ": samples not on the track, left out: " + left_out);
      const AlignedRun& a = runs.back().aligned;
      if (a.weighting == Weighting::distance)
        progress(job.logs[i] + ": no clock (t_s): weighted by the distance travelled");
      if (a.projection.off_perpendicular > 0) {
        progress(job.logs[i] + ": warning: " + std::to_string(a.projection.off_perpendicular) +
                 " samples' offsets are not square to the line (a projection fault: please report it with the log)");
      }
    }
    r.names.push_back(job.names.empty() ? file_stem(job.logs[i]) : job.names[i]);
  }
  return runs;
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

// The scored runs moved into r, and Table I.
void collect(std::vector<AnalysedRun>& runs, AnalyzeResult& r) {
  for (AnalysedRun& a : runs) {
    r.runs.push_back(std::move(a.metrics));
    r.aligned.push_back(std::move(a.aligned));
    r.scored_along.push_back(std::move(a.scored_along));
  }
  r.table = build_results_table(r.runs, r.names, r.track);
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

AnalyzeResult analyze_logs(const AnalyzeJob& job, const std::function<void(const std::string&)>& progress) {
  AnalyzeResult r;
  std::vector<AnalysedRun> runs = align_logs(job, r, progress);
  for (AnalysedRun& a : runs) score_aligned_run(a, job.options.metrics);
  collect(runs, r);
  return r;
}

void write_analysis(const AnalyzeJob& job, AnalyzeResult& r) {
  r.dirs = run_dirs(job, r.names);
  for (std::size_t i = 0; i < r.runs.size(); ++i)
    write_deviation_csv(r.dirs[i] + "/deviation.csv", r.aligned[i], r.scored_along[i]);
  write_run_files(job, r);
}

AnalyzeResult run_analyze_job(const AnalyzeJob& job, const std::function<void(const std::string&)>& progress) {
  if (job.out.empty()) return analyze_logs(job, progress);
  AnalyzeResult r;
  std::vector<AnalysedRun> runs = align_logs(job, r, progress);
  // Every log is aligned, so none will be refused: each run's deviation.csv is written on
  // its own threads while its metrics are computed: both only read the aligned run, and
  // the two fill each other's idle time (measured in bench/README.md's history). The
  // future joins in its destructor, also if the scoring throws.
  r.dirs = run_dirs(job, r.names);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const AnalysedRun& a = runs[i];
    std::future<void> deviation = start_beside(job.options.parallelism, [&] {
      write_deviation_csv(r.dirs[i] + "/deviation.csv", a.aligned, a.scored_along, job.options.parallelism);
    });
    score_aligned_run(runs[i], job.options.metrics);
    deviation.get();
  }
  collect(runs, r);
  write_run_files(job, r);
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
