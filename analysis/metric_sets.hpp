// Each set's figures on one channel, and the channel's metrics from them (the sets are
// set_membership's: the whole run, each lap, each (lap, region) and a curve's steady part,
// each kind). One pass adds each sample's terms to the sums of its run of samples' sets;
// then each set's order statistics (median |e|, spread, the largest excursion) are read
// from the samples where they lie, the sets shared out over the threads asked for. Sets
// that hold the very same samples (a kind with one region, a one-lap log's lap) are worked
// out once. Every figure is the same to the bit however many threads. Internal to
// analysis/ (metrics.cpp's compute_run_metrics is the way in).
#pragma once

#include <cstddef>
#include <vector>

#include "analysis/aligned_run.hpp"
#include "analysis/channel_metrics.hpp"
#include "analysis/error_stats.hpp"
#include "analysis/set_membership.hpp"
#include "core/track.hpp"

namespace magnav::metric_sets {

// Every set's figures on channel e (indexed as SetLayout), with `threads` (1 or 2) sharing
// the order statistics out.
std::vector<ErrorStats> set_figures(const AlignedRun& run, const Column<double>& e, const Membership& member,
                                    const SetLayout& layout, int threads);

// One channel's metrics over the scored samples [0, end) of a run that reached max_s_mm
// (s over laps): the figures of the whole run, of each region in each lap, of each lap and
// of each kind, with each lap's ends (a lap's start and end within completion_tolerance_mm
// of its start line count as crossing it).
ChannelMetrics channel_metrics(const AlignedRun& run, const Column<double>& e, Channel name, std::size_t end,
                               double max_s_mm, const Membership& member, const SetLayout& layout, const Track& track,
                               double completion_tolerance_mm, int threads);

}  // namespace magnav::metric_sets
