// Run metrics: deviation per track region, overall RMSE / IAE / max, completion, pitch.
//
// Integrals are trapezoidal over the real sample times, so irregular logging is exact:
// RMSE = sqrt(∫e² dt / T), mean |e| = ∫|e| dt / T, IAE = ∫|e| dt. A window the run never
// reached has no value (std::nullopt, null in JSON), never 0.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analysis/align.hpp"
#include "core/run_status.hpp"
#include "core/track.hpp"

namespace magnav {

struct MetricsOptions {
  EndRule end;                       // when the line is lost and the robot has fallen
  double steady_skip_mm = 150.0;     // curve steady state starts this far into the curve
  double completion_tolerance_mm = 15.0;  // reaching length - this counts as the end
};

// Statistics of the error over a set of samples.
struct ErrorStats {
  std::size_t samples = 0;
  double time_s = 0.0;
  std::optional<double> max_abs_mm, rmse_mm, mean_abs_mm, mean_signed_mm;
  double iae_mm_s = 0.0;
};

struct SegmentMetrics {
  std::string name;
  RegionKind kind = RegionKind::straight;
  double s_start_mm = 0.0, s_end_mm = 0.0;
  ErrorStats stats;
  std::optional<double> steady_state_mm;  // curve regions only
  bool completed = false;                 // the run passed the region's end
};

struct KindMetrics {
  ErrorStats stats;                        // all samples in regions of this kind
  std::optional<double> steady_state_mm;   // curve: over all curve regions
};

struct ChannelMetrics {
  std::string channel;
  ErrorStats overall;
  std::vector<SegmentMetrics> segments;
  KindMetrics straight, turn90, light_zone, curve;
};

struct RunMetrics {
  RunStatus status = RunStatus::completed;
  std::string status_reason;  // one sentence with the numbers behind the status
  double distance_mm = 0.0;   // where the run ended (loss onset, fall, or end of track)
  double max_s_mm = 0.0;
  double track_length_mm = 0.0;
  double duration_s = 0.0;
  std::size_t samples_total = 0, samples_used = 0, samples_scored = 0;
  ChannelMetrics primary;
  std::optional<ChannelMetrics> other;
  std::optional<double> pitch_std_deg, pitch_max_abs_deg;
  std::string pitch_source;
  std::string s_source;
};

RunMetrics compute_run_metrics(const AlignedRun& run, const Track& track, const MetricsOptions& options);

const KindMetrics& kind_metrics(const ChannelMetrics& m, RegionKind kind);

}  // namespace magnav
