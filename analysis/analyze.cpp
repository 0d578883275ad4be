#include "analysis/analyze.hpp"

#include "core/error.hpp"

namespace magnav {

RunMetrics analyze_telemetry(const TelemetryTable& log, const Track& track, const AnalysisOptions& options,
                             const std::string& source) {
  return compute_run_metrics(align_telemetry(log, track, options.align, source), track, options.metrics);
}

namespace {

// Only the columns the alignment reads: the others are skipped unparsed. Of those, the ones
// it falls back on are skipped too where the header has what it prefers (the sensor's pose
// over the axle's, the true pitch over the estimate, a pose over odometry and over a logged
// true error): over a third less to parse and hold for a simulator's log. Should a preferred column hold no value at all,
// the log is read again whole, so the alignment chooses exactly as it would have.
TelemetryTable read_aligned_columns(const std::string& path, const AnalysisOptions& options) {
  using C = TelemetryColumn;
  TelemetryReadOptions read = TelemetryReadOptions::contract_only();
  read.require_time = false;  // a log sampled by distance has no clock (weighted by distance)
  const auto wanted = aligned_telemetry_columns();
  read.columns.assign(wanted.begin(), wanted.end());
  read.renames = options.renames;
  read.skip_when_present = {{C::x_mm, {C::sx_mm, C::sy_mm}},
                            {C::y_mm, {C::sx_mm, C::sy_mm}},
                            {C::pitch_deg, {C::pitch_true_deg}},
                            {C::s_odom_mm, {C::sx_mm, C::sy_mm}},
                            {C::s_odom_mm, {C::x_mm, C::y_mm}},
                            {C::e_true_mm, {C::sx_mm, C::sy_mm}},
                            {C::e_true_mm, {C::x_mm, C::y_mm}}};
  TelemetryTable log = read_telemetry_csv(path, read);
  const auto preferred_empty = [&](C c) { return log.column(c) && !column_has_values(log, c); };
  if (preferred_empty(C::sx_mm) || preferred_empty(C::sy_mm) || preferred_empty(C::pitch_true_deg) ||
      preferred_empty(C::x_mm) || preferred_empty(C::y_mm)) {
    read.skip_when_present.clear();
    log = read_telemetry_csv(path, read);
  }
  return log;
}

}  // namespace

AlignedRun align_telemetry_file(const std::string& path, const Track& track, const AnalysisOptions& options) {
  return align_telemetry(read_aligned_columns(path, options), track, options.align, path);
}

AnalysedRun align_for_scoring(const std::string& path, const Track& track, const AnalysisOptions& options) {
  AnalysedRun r;
  if (track.branches.empty()) {
    r.aligned = align_telemetry_file(path, track, options);
    r.scored_along = track;
    return r;
  }
  TelemetryTable log = read_aligned_columns(path, options);
  ScoringRoute route = scoring_route(log, track, options.route, path);
  r.aligned = align_telemetry(std::move(log), route.track, options.align, path);
  r.metrics.route = std::move(route.route);
  r.scored_along = std::move(route.track);
  return r;
}

AnalysedRun analyze_telemetry_view(TelemetryView log, const Track& track, const AnalysisOptions& options, const std::string& source) {
  std::vector<std::vector<double>> converted;  // the columns in other units, in the contract's
  normalise_telemetry_view(log, options.renames, source, converted);
  AnalysedRun r;
  if (track.branches.empty()) {
    r.aligned = align_telemetry(log, track, options.align, source);
    r.scored_along = track;
  } else {
    // The branches driven are read from a table: a junction track's log is copied into one.
    TelemetryTable table;
    table.names = log.names;
    for (const std::span<const double> c : log.columns) table.columns.emplace_back(c.begin(), c.end());
    ScoringRoute route = scoring_route(table, track, options.route, source);
    r.aligned = align_telemetry(std::move(table), route.track, options.align, source);
    r.metrics.route = std::move(route.route);
    r.scored_along = std::move(route.track);
  }
  score_aligned_run(r, options.metrics);
  return r;
}

void score_aligned_run(AnalysedRun& r, const MetricsOptions& options) {
  std::optional<RunMetrics::Route> route = std::move(r.metrics.route);
  r.metrics = compute_run_metrics(r.aligned, r.scored_along, options);
  r.metrics.route = std::move(route);
}

AnalysedRun analyze_telemetry_file(const std::string& path, const Track& track, const AnalysisOptions& options) {
  AnalysedRun r = align_for_scoring(path, track, options);
  score_aligned_run(r, options.metrics);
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
