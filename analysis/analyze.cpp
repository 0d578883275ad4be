#include "analysis/analyze.hpp"

#include <future>
#include <stdexcept>

#include "core/concurrency.hpp"
#include "core/error.hpp"
#include "core/log_read.hpp"
#include "core/option_names.hpp"

namespace magnav {

namespace {

// Only the columns the alignment reads: the others are skipped unparsed. Of those, the ones
// it falls back on are skipped too where the header has what it prefers
// (aligned_telemetry_preferences): over a third less to parse and hold for a simulator's
// log. Should a preferred column hold no value at all, the log is read again whole, so the
// alignment chooses exactly as it would have.
TelemetryTable read_aligned_columns(const std::string& path, const AnalysisOptions& options) {
  using C = TelemetryColumn;
  TelemetryReadOptions read = TelemetryReadOptions::contract_only();
  read.require_time = false;  // a log sampled by distance has no clock (weighted by distance)
  const auto wanted = aligned_telemetry_columns();
  read.columns.assign(wanted.begin(), wanted.end());
  read.renames = options.renames;
  read.topic = options.topic;
  read.frame = options.frame;
  read.pitch_topic = options.pitch_topic;
  read.parallelism = options.parallelism;
  read.skip_when_present = aligned_telemetry_preferences();
  TelemetryTable log = read_log(path, read);
  const auto preferred_empty = [&](C c) { return log.column(c) && !column_has_values(log, c); };
  if (preferred_empty(C::sx_mm) || preferred_empty(C::sy_mm) || preferred_empty(C::pitch_true_deg) ||
      preferred_empty(C::x_mm) || preferred_empty(C::y_mm)) {
    read.skip_when_present.clear();
    log = read_log(path, read);
  }
  return log;
}

// One input read, routed and aligned (its metrics left to analyze_runs).
AnalysedRun aligned_run(const AnalysisInput& input, const Track& track, const AnalysisOptions& options) {
  TelemetryTable read;  // a file's columns
  TelemetryView log;
  std::vector<std::vector<double>> converted;  // a table's or view's columns in other units, in the contract's
  if (input.kind != AnalysisInput::Kind::file && !options.topic.empty()) {
    throw InputError(input.source + ": " + option_ref("topic") + " picks a bag's pose topic, and this log is columns");
  }
  if (input.kind != AnalysisInput::Kind::file && !options.pitch_topic.empty()) {
    throw InputError(input.source + ": " + option_ref("pitch_topic") +
                     " picks a bag's IMU topic, and this log is "
                     "columns");
  }
  if (input.kind != AnalysisInput::Kind::file && !options.frame.empty()) {
    throw InputError(input.source + ": " + option_ref("frame") +
                     " picks a path through a bag's transform tree, and "
                     "this log is columns");
  }
  switch (input.kind) {
    case AnalysisInput::Kind::file:
      read = read_aligned_columns(input.source, options);
      log = TelemetryView::of(read);
      break;
    case AnalysisInput::Kind::table:
      log = TelemetryView::of(*input.table);
      normalise_telemetry_view(log, options.renames, input.source, converted);
      break;
    case AnalysisInput::Kind::view:
      log = input.view;
      normalise_telemetry_view(log, options.renames, input.source, converted);
      break;
  }
  AnalysedRun r;
  ScoringRoute route = scoring_route(log, track, options.route, input.source);
  r.route = std::move(route.route);
  r.scored_along = std::move(route.track);
  // A file read here is given away: its time and pitch columns become the run's.
  r.aligned = input.kind == AnalysisInput::Kind::file
                  ? align_telemetry(std::move(read), r.scored_along, options.align, input.source)
                  : align_telemetry(log, r.scored_along, options.align, input.source);
  return r;
}

}  // namespace

std::vector<AnalysedRun> analyze_runs(std::span<const AnalysisInput> inputs, const Track& track,
                                      std::span<const AnalysisOptions> options, const AnalysisHooks& hooks,
                                      AnalysisStage through) {
  if (options.size() != 1 && options.size() != inputs.size()) {
    throw std::logic_error("analyze_runs: one set of options for all inputs, or one each");
  }
  const auto options_of = [&](std::size_t i) {
    AnalysisOptions o = options[options.size() == 1 ? 0 : i];  // each stage as parallel as the analysis may be
    o.align.parallelism = o.metrics.parallelism = o.parallelism;
    return o;
  };
  std::vector<AnalysedRun> runs;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (hooks.reading) hooks.reading(i);
    runs.push_back(aligned_run(inputs[i], track, options_of(i)));
    if (hooks.aligned) hooks.aligned(i, runs.back());
  }
  if (through == AnalysisStage::aligned) return runs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const AnalysisOptions o = options_of(i);
    // The future joins in its destructor, also if the scoring throws.
    std::future<void> beside;
    if (hooks.beside_scoring) beside = start_beside(o.parallelism, [&] { hooks.beside_scoring(i, runs[i]); });
    runs[i].metrics = compute_run_metrics(runs[i].aligned, runs[i].scored_along, o.metrics);
    runs[i].metrics.route = runs[i].route;
    if (beside.valid()) beside.get();
  }
  return runs;
}

AnalysedRun analyze_run(const AnalysisInput& input, const Track& track, const AnalysisOptions& options,
                        AnalysisStage through) {
  return std::move(analyze_runs({&input, 1}, track, {&options, 1}, {}, through).front());
}

std::span<const DeclaredField<AnalysisOptions>> analysis_option_fields() {
  using O = AnalysisOptions;
  using B = Bounds;
  static const DeclaredField<O> kFields[] = {
      {"lost_threshold_mm", "mm", B::positive(), "|e_true| beyond which the line is lost",
       field_of<O>(MAGNAV_MEMBER(metrics.end.lost_threshold_mm))},
      {"lost_time_s", "s", B::non_negative(), "how long the line must be lost to end the run",
       field_of<O>(MAGNAV_MEMBER(metrics.end.lost_time_s))},
      {"lost_distance_mm", "mm", B::non_negative(),
       "a log without a clock: over how much travel the line must be lost to end the run",
       field_of<O>(MAGNAV_MEMBER(metrics.lost_distance_mm))},
      {"fall_deg", "deg", B::positive(), "|pitch| beyond which the robot fell",
       field_of<O>(MAGNAV_MEMBER(metrics.end.fall_deg))},
      {"steady_skip_mm", "mm", B::non_negative(), "curve steady state starts this far into the curve",
       field_of<O>(MAGNAV_MEMBER(metrics.steady_skip_mm))},
      {"completion_tolerance_mm", "mm", B::non_negative(), "an open track counts as completed this close to its end",
       field_of<O>(MAGNAV_MEMBER(metrics.completion_tolerance_mm))},
      {"distance_gate_mm", "mm", B::non_negative(),
       "a sample farther than this from the line is off it (not scored; 0: 200, or the line's width where wider)",
       field_of<O>(MAGNAV_MEMBER(align.gate_distance_mm))},
      {"heading_gate_deg", "deg", B::closed(0.0, 180.0), "a heading this far off the line's is against it (not scored)",
       field_of<O>(MAGNAV_MEMBER(align.gate_heading_deg))},
      {"start_distance_mm", "mm", B::non_negative(), "open track: the log's first pose at most this far from its start",
       field_of<O>(MAGNAV_MEMBER(align.start_distance_mm))},
      {"t_start", "s", {}, "leave out the samples before this time", field_of<O>(MAGNAV_MEMBER(align.t_start_s))},
      {"t_end", "s", {}, "leave out the samples after this time", field_of<O>(MAGNAV_MEMBER(align.t_end_s))},
      {"sensor_lead_mm",
       "mm",
       {},
       "how far the sensor leads the axle: added to s_odom_mm for a log without a pose; a log of the axle's "
       "pose alone is scored this far ahead of it along heading_rad",
       field_of<O>(MAGNAV_MEMBER(align.sensor_lead_mm))},
      {"max_speed_mm_s", "mm/s", B::positive(),
       "a pose whose closest point lies farther along the line than this speed (plus 50 mm) allows since the last one "
       "is too_fast (not scored)",
       field_of<O>(MAGNAV_MEMBER(align.max_speed_mm_s))},
      {"topic",
       "",
       {},
       "a bag's pose topic (default: the one topic whose messages carry a pose)",
       field_of<O>(MAGNAV_MEMBER(topic))},
      {"frame",
       "",
       {},
       "a bag's transform tree: the pose of CHILD in PARENT, PARENT:CHILD (e.g. map:base_link), composed through /tf "
       "and /tf_static, read instead of a pose topic",
       field_of<O>(MAGNAV_MEMBER(frame))},
      {"pitch_topic",
       "",
       {},
       "a bag's IMU topic (sensor_msgs/msg/Imu): its orientation's pitch, interpolated at each pose, is the log's "
       "pitch_deg",
       field_of<O>(MAGNAV_MEMBER(pitch_topic))},
      {"route_end_tag", "", B::closed(0.0, 1 << 30),
       "track with junctions: the route ends at this tag, a stop (0: at the route's end)",
       field_of<O>(MAGNAV_MEMBER(route.end_tag))},
  };
  return kFields;
}

}  // namespace magnav
