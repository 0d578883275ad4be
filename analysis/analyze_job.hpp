// `magnav analyze` and `magnav check` as library calls: logs + a track -> metrics.json per
// run and Table I; metrics.json + a limits file -> the violations.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/analyze.hpp"
#include "analysis/report.hpp"

namespace magnav {

struct AnalyzeJob {
  std::vector<std::string> logs;   // telemetry CSV files, one run each
  std::vector<std::string> names;  // Table I column names: one per log, or none (file names)
  std::string track;               // track JSON file
  std::string out;                 // "" : write nothing, only return the results
  AnalysisOptions options;
};

struct AnalyzeResult {
  std::vector<RunMetrics> runs;
  std::vector<std::string> names;
  ResultsTable table;
};

// Computes every run before anything is written, so a bad second log leaves no output.
// With `out`: out/metrics.json, regions.md, regions.csv and deviation.csv (one run) or
// the same in out/<slug of name>/ (several), and out/table1.{md,csv,tex}. `progress` hears each log's name before it is read, and a line
// on the samples it left out.
AnalyzeResult run_analyze_job(const AnalyzeJob& job, const std::function<void(const std::string&)>& progress);

struct CheckResult {
  std::size_t limits = 0;
  std::vector<std::string> violations;  // one line each, e.g. "overall.rmse_mm = 3.4 > max 3"
};

// Reads both files; throws InputError for a malformed file or a path the metrics lack.
CheckResult check_metrics_file(const std::string& metrics_path, const std::string& limits_path);

// "IR Optical (Control)" -> "ir-optical-control": a folder name for a run.
std::string name_slug(const std::string& name);

}  // namespace magnav
