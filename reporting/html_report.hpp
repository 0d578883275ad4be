// One self-contained HTML page of one run or a comparison of several: a header per run
// (status, distance, channel, weighting, laps), its checks, its figures (inline SVG), its
// regions lap by lap, Table I, what was left out and the options used; for several runs
// first a comparison table (best per row marked), Table I and the comparison figures.
// Nothing on the page is fetched: no script, font, stylesheet or image from outside it.
//
// Every number a table shows carries the metrics.json path it was read from
// (data-path="overall.rmse_mm"), so a test can hold the page to the file.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/check_report.hpp"
#include "analysis/metrics.hpp"

namespace magnav {

struct ReportFigure {
  std::string id;     // anchor within its section: "error-vs-distance"
  std::string title;  // caption
  std::string svg;    // an SVG document as magnav writes it
};

struct ReportVideo {
  std::string title;
  std::string src;  // a path relative to the page, or a data: URI (embedded)
};

struct ReportRun {
  std::string name;
  std::string dir;  // the folder it was read from, as given
  RunMetrics metrics;
  nlohmann::json doc;  // its metrics.json: the options, the left-out counts, a simulation's block
  std::vector<ReportFigure> figures;
  std::vector<std::string> notes;  // the figures it cannot have, and why
  std::optional<CheckReport> checks;
};

struct Report {
  std::string title;
  std::vector<ReportRun> runs;
  std::vector<ReportFigure> comparison;       // several runs: drawn on the same axes
  std::vector<std::string> comparison_notes;  // why there are none, when there are none
  std::vector<ReportVideo> videos;
};

// The page. Same report, same bytes: nothing on it depends on the clock or the machine.
std::string report_to_html(const Report& report);

}  // namespace magnav
