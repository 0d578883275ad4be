// What analysis writes: metrics.json (schema below) and the paper's Table I in Markdown,
// CSV and a LaTeX tabular for IEEEtran.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/metrics.hpp"

namespace magnav {

inline constexpr int kMetricsSchemaVersion = 1;

struct RunInputs {
  std::string name;       // shown in the table header
  std::string telemetry;  // file names, recorded in metrics.json
  std::string track;
};

nlohmann::json metrics_to_json(const RunMetrics& m, const RunInputs& inputs);

// metrics.json read back (a sweep's resume cache, a baseline): the inverse of
// metrics_to_json over what it writes, so that metrics_to_json(metrics_from_json(j)) == j.
// What metrics.json leaves out comes back empty: per-kind IAE, the mean signed error, the
// second channel's segments. Throws InputError naming `source` and the JSON path.
RunMetrics metrics_from_json(const nlohmann::json& j, const std::string& source, RunInputs* inputs = nullptr);

// Table I: one column per run. Cells are derived from the data: a number, "Track lost
// (failed)" where the run ended inside a window, "N/A (failed prior)" where it never got
// there, "N/A (incomplete run)" for whole-run figures of an incomplete run.
struct ResultsTable {
  std::vector<std::string> run_names;
  std::vector<std::string> metric_names;        // plain text
  std::vector<std::string> metric_names_latex;
  std::vector<std::vector<std::string>> cells;        // [metric][run], plain text
  std::vector<std::vector<std::string>> cells_latex;  // [metric][run]
};

ResultsTable build_results_table(const std::vector<RunMetrics>& runs, const std::vector<std::string>& names,
                                 const Track& track);
std::string table_to_markdown(const ResultsTable& t);
std::string table_to_csv(const ResultsTable& t);
std::string table_to_latex(const ResultsTable& t);

}  // namespace magnav
