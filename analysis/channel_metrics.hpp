// One error channel's metrics: the whole run's figures, each region's in each lap, each
// lap's and each kind's. Their own header: metric_sets works them out and metrics.hpp's
// RunMetrics holds them, neither including the other.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analysis/channel.hpp"
#include "analysis/error_stats.hpp"
#include "core/track.hpp"

namespace magnav {

struct SegmentMetrics {
  std::string name;
  RegionKind kind = RegionKind::straight;
  RegionShape shape;                        // the line's turn (and a curve's radius), where known
  int lap = -1;                             // on a loop, the lap; -1 on an open track
  double s_start_mm = 0.0, s_end_mm = 0.0;  // within the lap
  ErrorStats stats;
  std::optional<double> steady_state_mm;  // curve regions only
  bool completed = false;                 // the run passed the region's end
};

struct KindMetrics {
  ErrorStats stats;  // all samples in regions of this kind
  // curve: each curve's (and lap's) steady state, their mean weighted by the span each covers
  std::optional<double> steady_state_mm;
};

// One lap of a loop, counted at the start line.
struct LapMetrics {
  int lap = 0;
  double t_start_s = 0.0, t_end_s = 0.0;  // NaN without a clock
  bool complete = false;                  // the lap was driven from the start line round to it again
  ErrorStats stats;
};

struct ChannelMetrics {
  Channel channel = Channel::truth;
  ErrorStats overall;
  std::vector<SegmentMetrics> segments;  // region by region (lap by lap on a loop)
  std::vector<LapMetrics> laps;          // loops only
  // Each kind's figures, indexed by RegionKind (junction and branch reported only on tracks
  // with junctions, corner on tracks segmented from their curvature: kind_reported).
  std::array<KindMetrics, kRegionKindCount> kinds;
  const KindMetrics& kind(RegionKind k) const { return kinds[static_cast<std::size_t>(k)]; }
  KindMetrics& kind(RegionKind k) { return kinds[static_cast<std::size_t>(k)]; }
};

}  // namespace magnav
