// The whole analysis of one run: telemetry (file or table) + track -> RunMetrics.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "analysis/align.hpp"
#include "analysis/metrics.hpp"

namespace magnav {

struct AnalysisOptions {
  AlignOptions align;
  MetricsOptions metrics;
  // NEW=OLD: the log's column OLD read as NEW (see TelemetryReadOptions::renames).
  std::vector<std::pair<std::string, std::string>> renames;
};

struct AnalysedRun {
  AlignedRun aligned;
  RunMetrics metrics;
};

RunMetrics analyze_telemetry(const TelemetryTable& log, const Track& track, const AnalysisOptions& options,
                             const std::string& source);
// Reads only the columns the alignment reads (in any unit the suffixes name, after the
// renames) and aligns them with the track.
AlignedRun align_telemetry_file(const std::string& path, const Track& track, const AnalysisOptions& options);
// The same, then the metrics.
AnalysedRun analyze_telemetry_file(const std::string& path, const Track& track, const AnalysisOptions& options);

// "NEW=OLD" -> {NEW, OLD}; throws InputError naming --rename.
std::pair<std::string, std::string> parse_rename(const std::string& text);

}  // namespace magnav
