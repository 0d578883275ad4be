// The whole analysis of one run: telemetry (file or table) + track -> RunMetrics.
#pragma once

#include <string>

#include "analysis/align.hpp"
#include "analysis/metrics.hpp"

namespace magnav {

struct AnalysisOptions {
  AlignOptions align;
  MetricsOptions metrics;
};

RunMetrics analyze_telemetry(const TelemetryTable& log, const Track& track, const AnalysisOptions& options,
                             const std::string& source);
RunMetrics analyze_telemetry_file(const std::string& path, const Track& track, const AnalysisOptions& options);

}  // namespace magnav
