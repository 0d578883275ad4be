// The paper's Table I from any runs' metrics, in Markdown, CSV and a LaTeX tabular for
// IEEEtran; and the per-region table of one run, for any track.
#pragma once

#include <string>
#include <vector>

#include "analysis/metrics.hpp"

namespace magnav {

struct RunInputs {
  std::string name;       // shown in the table header
  std::string telemetry;  // file names, recorded in metrics.json
  std::string track;
};

// Table I: one column per run. Cells are derived from the data: a number, "Track lost
// (failed)" where the run ended inside a window, "N/A (failed prior)" where it never got
// there, "N/A (incomplete run)" for whole-run figures of an incomplete run.
struct ResultsTable {
  std::vector<std::string> run_names;
  std::vector<std::string> metric_names;  // plain text
  std::vector<std::string> metric_names_latex;
  // Each row's figure in the columns' metrics.json (primary channel), or "" for a row of
  // words (status, channel, weighting): how a report ties a cell to the file.
  std::vector<std::string> metric_paths;
  std::vector<std::vector<std::string>> cells;        // [metric][run], plain text
  std::vector<std::vector<std::string>> cells_latex;  // [metric][run]
  std::vector<std::vector<bool>> cell_is_number;      // [metric][run]: a figure, not words ("N/A ...", a status)
};

ResultsTable build_results_table(const std::vector<RunMetrics>& runs, const std::vector<std::string>& names,
                                 const Track& track);
// The same table for runs read back from metrics.json, without their tracks: each column's
// windows are the regions its own metrics list (its first lap's on a loop), so runs on
// different tracks may share a table.
ResultsTable build_results_table_from_segments(const std::vector<RunMetrics>& runs,
                                               const std::vector<std::string>& names);
std::string table_to_markdown(const ResultsTable& t);
std::string table_to_csv(const ResultsTable& t);
std::string table_to_latex(const ResultsTable& t);

// One run's regions (lap by lap on a loop), its laps and the whole run: samples, max |e|,
// RMSE, mean signed error, median |e|, std of e. For any track.
std::string regions_to_markdown(const RunMetrics& m);
std::string regions_to_csv(const RunMetrics& m);

// The rows of that table as text, for any back-end; `path` is the row's figures in
// metrics.json ("segments.3", "laps.0", "overall").
struct RegionRow {
  std::string name, kind, shape, lap, s_range, samples, max_abs, rmse, mean_signed, median_abs, std;
  std::string s_start_mm, s_end_mm;  // the range's ends, for the CSV ("" for a lap or the run)
  std::string turn_deg, radius_mm;   // the shape's numbers, for the CSV
  std::string path;
};
std::vector<RegionRow> region_rows(const RunMetrics& m);
// "Regions: by the track file's region rule. RMSE and mean e weighted by time (the log's clock)."
std::string regions_caption(const RunMetrics& m);

}  // namespace magnav
