#include "analysis/analyze.hpp"

#include "core/error.hpp"

namespace magnav {

RunMetrics analyze_telemetry(const TelemetryTable& log, const Track& track, const AnalysisOptions& options,
                             const std::string& source) {
  return compute_run_metrics(align_telemetry(log, track, options.align, source), track, options.metrics);
}

namespace {

// Only the columns the alignment reads: the others are skipped unparsed.
TelemetryTable read_aligned_columns(const std::string& path, const AnalysisOptions& options) {
  TelemetryReadOptions read = TelemetryReadOptions::contract_only();
  const auto wanted = aligned_telemetry_columns();
  read.columns.assign(wanted.begin(), wanted.end());
  read.renames = options.renames;
  return read_telemetry_csv(path, read);
}

}  // namespace

AlignedRun align_telemetry_file(const std::string& path, const Track& track, const AnalysisOptions& options) {
  return align_telemetry(read_aligned_columns(path, options), track, options.align, path);
}

AnalysedRun analyze_telemetry_file(const std::string& path, const Track& track, const AnalysisOptions& options) {
  AnalysedRun r;
  if (track.branches.empty()) {
    r.aligned = align_telemetry_file(path, track, options);
    r.metrics = compute_run_metrics(r.aligned, track, options.metrics);
    r.scored_along = track;
    return r;
  }
  const TelemetryTable log = read_aligned_columns(path, options);
  ScoringRoute route = scoring_route(log, track, options.route, path);
  r.aligned = align_telemetry(log, route.track, options.align, path);
  r.metrics = compute_run_metrics(r.aligned, route.track, options.metrics);
  r.metrics.route = std::move(route.route);
  r.scored_along = std::move(route.track);
  return r;
}

std::pair<std::string, std::string> parse_rename(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError("--rename " + text + ": expected NEW=OLD, e.g. x_m=odom_x");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace magnav
