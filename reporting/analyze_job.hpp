// `magnav analyze` and `magnav check` as library calls: logs + a track -> metrics.json per
// run and Table I; metrics.json + a limits file -> the violations.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/analyze.hpp"
#include "analysis/check_report.hpp"
#include "analysis/report.hpp"
#include "core/track_points.hpp"

namespace magnav {

struct AnalyzeJob {
  std::vector<std::string> logs;   // telemetry CSV files, one run each
  std::vector<std::string> names;  // Table I column names: one per log, or none (file names)
  std::string track;               // track JSON file, or a CSV of points
  std::string out;                 // "" : write nothing, only return the results
  AnalysisOptions options;
  std::vector<ErrorChannel> channels;  // one per log, or none (options.align.channel for all)
  SegmentRule segments;                // a track that declares no regions: its segments
  CourseOptions course;                // what a course does not say itself: closed, its line's width
};

struct AnalyzeResult {
  std::vector<RunMetrics> runs;
  std::vector<AlignedRun> aligned;  // the samples behind each run's metrics
  std::vector<std::string> names;
  std::vector<std::string> dirs;    // where each run's files went (empty without `out`)
  Track track;                      // the track file's (on one with junctions: the layout)
  std::vector<Track> scored_along;  // each run's: the track, or the route it drove
  ResultsTable table;
};

// Called for each log once aligned, before any is scored or a file written: throws
// InputError to refuse the log (analyze with figures refuses a figure the log cannot
// give).
using RefuseAligned = std::function<void(std::size_t log, const AlignedRun&)>;

// Reads and aligns every log before anything is written, so a log it refuses (a bad second
// log) leaves no output; each run's deviation.csv is then written while its metrics are
// computed. With `out`: out/metrics.json, regions.md, regions.csv and deviation.csv (one
// run) or the same in out/<slug of name>/ (several), and out/table1.{md,csv,tex}.
// `progress` hears each log's name before it is read, and a line on the samples it left
// out.
AnalyzeResult run_analyze_job(const AnalyzeJob& job, const std::function<void(const std::string&)>& progress,
                              const RefuseAligned& refuse = {});

struct CheckJob {
  std::string metrics;              // metrics.json to check
  std::string limits;               // a limits file, or ""
  std::string baseline;             // a reference run's metrics.json, or ""
  double max_regression_pct = 5.0;  // how much worse than the baseline a figure may be
  std::string junit, markdown;      // report files to write, or ""
};

// Reads the files, evaluates, writes the reports (atomically, also when checks fail).
// Throws InputError for a malformed file, a path the metrics lack, or neither limits nor
// a baseline to check against.
CheckReport run_check_job(const CheckJob& job);
// The same checks with nothing written (a report shows them).
CheckReport evaluate_check_job(const CheckJob& job);
// The checks of a metrics document against a limits document and a baseline run's metrics
// (each may be null), each named as its file is in the messages and the reports.
CheckReport check_metrics(const nlohmann::json& metrics, const std::string& metrics_name, const nlohmann::json* limits,
                          const std::string& limits_name, const nlohmann::json* baseline,
                          const std::string& baseline_name, double max_regression_pct);

}  // namespace magnav
