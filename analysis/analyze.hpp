// The whole analysis of one run: telemetry (file or table) + track -> RunMetrics.
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "analysis/align.hpp"
#include "analysis/metrics.hpp"
#include "analysis/route_taken.hpp"
#include "core/bounds.hpp"

namespace magnav {

struct AnalysisOptions {
  AlignOptions align;
  MetricsOptions metrics;
  // NEW=OLD: the log's column OLD read as NEW (see TelemetryReadOptions::renames).
  std::vector<std::pair<std::string, std::string>> renames;
  // A track with junctions: the plan and where the route ends (scoring_route).
  RouteRequest route;
};

// analyze's numeric options, declared once for the CLI (`--lost-threshold-mm`) and Python
// (`lost_threshold_mm=`): the name (the flag is it with '-' for '_'), what it means, its
// bounds, whether --help shows its default, and the field it sets.
struct AnalysisNumberOption {
  const char* name;
  const char* help;
  Bounds bounds;
  bool show_default;
  double& (*field)(AnalysisOptions&);
};
std::span<const AnalysisNumberOption> analysis_number_options();

struct AnalysedRun {
  AlignedRun aligned;
  RunMetrics metrics;
  Track scored_along;  // the track, or on one with junctions the route (scoring_route)
};

RunMetrics analyze_telemetry(const TelemetryTable& log, const Track& track, const AnalysisOptions& options,
                             const std::string& source);
// Reads only the columns the alignment reads (in any unit the suffixes name, after the
// renames) and aligns them with the track.
AlignedRun align_telemetry_file(const std::string& path, const Track& track, const AnalysisOptions& options);
// The same, then the metrics. On a track with junctions the log is scored along the route
// it drove (scoring_route), which metrics.route reports.
AnalysedRun analyze_telemetry_file(const std::string& path, const Track& track, const AnalysisOptions& options);
// A log already in memory, where it lies, by the names and unit suffixes of the CSV
// (renames and units as the reader applies them: only a column in another unit is copied,
// converted), aligned and scored as the file would be. `source` names it in messages.
AnalysedRun analyze_telemetry_view(TelemetryView log, const Track& track, const AnalysisOptions& options, const std::string& source);
// Its two halves, for a caller with work to do in between (analyze writes deviation.csv
// while the metrics are computed: both only read the aligned run). The first reads and
// aligns the log, along the route it drove on a track with junctions (metrics.route set,
// the rest of metrics empty); the second computes the metrics along r.scored_along,
// keeping the route. Only the first refuses a log (InputError).
AnalysedRun align_for_scoring(const std::string& path, const Track& track, const AnalysisOptions& options);
void score_aligned_run(AnalysedRun& r, const MetricsOptions& options);

// "NEW=OLD" -> {NEW, OLD}; throws InputError naming --rename.
std::pair<std::string, std::string> parse_rename(const std::string& text);

}  // namespace magnav
