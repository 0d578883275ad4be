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
// over the axle's, unless a heading is taken at the axle; the true pitch over the estimate,
// a pose over odometry and over a logged true error): over a third less to parse and hold for a simulator's log. Should a preferred column hold no value at all,
// the log is read again whole, so the alignment chooses exactly as it would have.
TelemetryTable read_aligned_columns(const std::string& path, const AnalysisOptions& options) {
  using C = TelemetryColumn;
  TelemetryReadOptions read = TelemetryReadOptions::contract_only();
  read.require_time = false;  // a log sampled by distance has no clock (weighted by distance)
  const auto wanted = aligned_telemetry_columns();
  read.columns.assign(wanted.begin(), wanted.end());
  read.renames = options.renames;
  read.skip_when_present = {{C::x_mm, {C::sx_mm, C::sy_mm}, {C::heading_rad}},
                            {C::y_mm, {C::sx_mm, C::sy_mm}, {C::heading_rad}},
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

std::span<const AnalysisNumberOption> analysis_number_options() {
  using O = AnalysisOptions;
  static constexpr AnalysisNumberOption kOptions[] = {
      {"lost_threshold_mm", "|e_true| beyond which the line is lost", Bounds::positive(), true,
       [](O& o) -> double& { return o.metrics.end.lost_threshold_mm; }},
      {"lost_time_s", "how long the line must be lost to end the run", Bounds::non_negative(), true,
       [](O& o) -> double& { return o.metrics.end.lost_time_s; }},
      {"lost_distance_mm", "a log without a clock: over how much travel the line must be lost to end the run",
       Bounds::non_negative(), true, [](O& o) -> double& { return o.metrics.lost_distance_mm; }},
      {"fall_deg", "|pitch| beyond which the robot fell", Bounds::positive(), true,
       [](O& o) -> double& { return o.metrics.end.fall_deg; }},
      {"steady_skip_mm", "curve steady state starts this far into the curve", Bounds::non_negative(), true,
       [](O& o) -> double& { return o.metrics.steady_skip_mm; }},
      {"completion_tolerance_mm", "an open track counts as completed this close to its end", Bounds::non_negative(), true,
       [](O& o) -> double& { return o.metrics.completion_tolerance_mm; }},
      {"distance_gate_mm", "a sample farther than this from the line is off it (not scored)", Bounds::positive(), true,
       [](O& o) -> double& { return o.align.gate_distance_mm; }},
      {"heading_gate_deg", "a heading this far off the line's is against it (not scored)", Bounds::closed(0.0, 180.0), true,
       [](O& o) -> double& { return o.align.gate_heading_deg; }},
      {"start_distance_mm", "open track: the log's first pose at most this far from its start", Bounds::non_negative(), true,
       [](O& o) -> double& { return o.align.start_distance_mm; }},
      {"t_start", "leave out the samples before this time (s)", {}, false, [](O& o) -> double& { return o.align.t_start_s; }},
      {"t_end", "leave out the samples after this time (s)", {}, false, [](O& o) -> double& { return o.align.t_end_s; }},
      {"sensor_lead_mm", "how far the sensor leads the axle: added to s_odom_mm for a log without a pose; a log of the axle's "
       "pose alone is scored this far ahead of it along heading_rad", {}, true,
       [](O& o) -> double& { return o.align.sensor_lead_mm; }},
      {"max_speed_mm_s",
       "a pose whose closest point lies farther along the line than this speed (plus 50 mm) allows since the last one is "
       "too_fast (not scored)",
       Bounds::positive(), true, [](O& o) -> double& { return o.align.max_speed_mm_s; }},
  };
  return kOptions;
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
