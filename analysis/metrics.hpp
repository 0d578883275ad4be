// Run metrics: deviation per track region (per lap on a loop), overall RMSE / IAE / max,
// completion, pitch and heading.
//
// Integrals are trapezoidal over the real sample times, so irregular logging is exact:
// RMSE = sqrt(∫e² dt / T), mean |e| = ∫|e| dt / T, IAE = ∫|e| dt; beside them the plain
// per-sample figures (median |e|, std of e, mean |e| over samples). A log without a clock
// is weighted the same way by the distance travelled along the line instead (ds for dt;
// ∫|e| ds is then the area between path and line, mm², and there is no IAE). Only samples
// on the track with a value in the channel count; a window the run never reached has no
// value (std::nullopt, null in JSON), never 0. A sample on a region's end belongs to the
// next.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analysis/align.hpp"
#include "analysis/channel_metrics.hpp"
#include "analysis/error_stats.hpp"
#include "core/run_status.hpp"
#include "core/track.hpp"

namespace magnav {

struct MetricsOptions {
  EndRule end;  // when the line is lost and the robot has fallen
  // A log without a clock: the line lost over this distance travelled ends the run (the
  // 0.5 s of EndRule::lost_time_s at the paper robot's 130 mm/s cruise).
  double lost_distance_mm = 65.0;
  double steady_skip_mm = 150.0;          // curve steady state starts this far into the curve
  double completion_tolerance_mm = 15.0;  // reaching length - this counts as the end
  // Whether a long log's metrics use a second core (analyze_run sets it). Not a gate.
  Parallelism parallelism;
};

// What the heading column says about the line's tangent, over the scored samples, at the
// axle (or the sensor, for a log that places no axle: AlignedRun::heading_at).
struct HeadingStats {
  HeadingPoint at = HeadingPoint::axle;
  std::size_t samples = 0;
  std::optional<double> rms_deg, max_abs_deg;
};

// The gates and tolerances a run was analysed with, recorded beside its figures.
struct AnalysisGates {
  MetricsOptions metrics;
  AlignOptions align;
};

struct RunMetrics {
  RunStatus status = RunStatus::completed;
  std::string status_reason;  // one sentence with the numbers behind the status
  double distance_mm = 0.0;   // where the run ended (loss onset, fall, or end of track); on a loop, how far it drove
  double max_s_mm = 0.0;
  double track_length_mm = 0.0;
  bool closed = false;
  int laps_completed = 0;  // loops: laps driven start line to start line
  Weighting weighting = Weighting::time;
  std::optional<double> duration_s;  // first to last scored sample; none without a clock
  std::size_t samples_total = 0, samples_used = 0, samples_scored = 0;
  // The aligned run's index after its last scored sample (its figures stop there: after a
  // loss the robot's wandering is no lateral error): the first sample on the track past the
  // run's end, else the run's size. In memory only: metrics.json holds no samples.
  std::size_t scored_end = 0;
  OutsideCounts outside;
  ProjectionCheck projection;
  // Where the track's regions came from, and the rule when from its curvature.
  RegionSource regions_from = RegionSource::declared;
  std::optional<SegmentRule> segment_rule;
  ChannelMetrics primary;
  std::optional<ChannelMetrics> other;
  std::optional<double> pitch_std_deg, pitch_max_abs_deg;
  std::optional<HeadingStats> heading;  // when the log has a heading
  std::string pitch_source;
  std::string s_source;
  AnalysisGates gates;
  // On a track with junctions, the branches (in order): planned, when a plan is known (a
  // scenario's route, analyze's route option); taken, when the log shows it (a pose).
  struct Route {
    std::optional<std::vector<std::string>> planned, taken;
  };
  std::optional<Route> route;
};

RunMetrics compute_run_metrics(const AlignedRun& run, const Track& track, const MetricsOptions& options);

// Kinds reported only for a run whose track has regions of them (junctions and branches on
// tracks with junctions, corners on tracks segmented from their curvature): metrics.json of
// other tracks is as before. kind_reported: whether metrics.json holds the kind for `m`.
bool kind_is_optional(RegionKind kind);
bool kind_reported(const ChannelMetrics& m, RegionKind kind);

// The run's metrics with `channel` as the primary one: the other channel swapped in when
// that is the one asked for. Null when the run has no such channel.
std::optional<RunMetrics> metrics_on_channel(const RunMetrics& m, Channel channel);

}  // namespace magnav
