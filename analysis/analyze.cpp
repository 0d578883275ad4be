#include "analysis/analyze.hpp"

namespace magnav {

RunMetrics analyze_telemetry(const TelemetryTable& log, const Track& track, const AnalysisOptions& options,
                             const std::string& source) {
  return compute_run_metrics(align_telemetry(log, track, options.align, source), track, options.metrics);
}

RunMetrics analyze_telemetry_file(const std::string& path, const Track& track, const AnalysisOptions& options) {
  // Only the contract's columns matter here: skip parsing anything else.
  TelemetryTable log = read_telemetry_csv(path, {.keep_extra_columns = false});
  return analyze_telemetry(log, track, options, path);
}

}  // namespace magnav
