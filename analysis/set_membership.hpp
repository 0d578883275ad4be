// The sets of samples a run's error statistics are taken over, and which of them each
// sample belongs to. Sets: the whole run; each lap; each (lap, region), and a curve's from
// steady_skip_mm in; each kind. Neighbouring samples share their sets until one crosses a
// region's edge or the start line (or leaves the line), so a log that keeps to the line is
// a few hundred runs of samples with one list of sets each, however long it is. Internal
// to analysis/ (metric_sets reads each set's figures from it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/aligned_run.hpp"
#include "core/track.hpp"

namespace magnav::metric_sets {

// Where each set is in the list of sets (a closed track's laps first_lap, first_lap + 1, ...).
struct SetLayout {
  std::size_t regions = 0, laps = 1;
  int first_lap = 0;
  std::size_t overall() const { return 0; }
  std::size_t lap(int lap_number) const { return 1 + static_cast<std::size_t>(lap_number - first_lap); }
  std::size_t region(int lap_number, std::size_t r) const {
    return 1 + laps + static_cast<std::size_t>(lap_number - first_lap) * regions + r;
  }
  std::size_t region_steady(int lap_number, std::size_t r) const { return region(lap_number, r) + laps * regions; }
  std::size_t kind(std::size_t kind_index) const { return 1 + laps + 2 * laps * regions + kind_index; }
  std::size_t count() const { return kind(0) + kRegionKindCount; }
  // A steady set's figures are its sums' only (no order statistics: nothing reports them).
  bool is_steady(std::size_t set) const {
    const std::size_t region0 = region(first_lap, 0);
    return set >= region0 + laps * regions && set < kind(0);
  }
  bool operator==(const SetLayout&) const = default;
};

// The layout of the samples [0, end) on the track: on a loop, the laps they are in.
SetLayout layout_of_sets(const AlignedRun& run, const Track& track, std::size_t end);

// The sets of each sample on the track, as runs of neighbouring samples with one list (a
// run ends where the list changes or a sample is off the track), not a number a sample.
struct Membership {
  struct Run {
    std::size_t begin, stop;  // samples [begin, stop), all on the track
    uint32_t list;
  };
  std::vector<Run> runs;             // in sample order; samples off the track are in none
  std::vector<uint32_t> list_begin;  // list k: entries [list_begin[k], list_begin[k + 1])
  std::vector<uint32_t> entries;
  std::span<const uint32_t> sets(uint32_t list) const {
    return {entries.data() + list_begin[list], entries.data() + list_begin[list + 1]};
  }
};

// The sets of the samples [0, end) (the scored ones), worked out once for both channels.
Membership membership_of(const AlignedRun& run, std::size_t end, const SetLayout& layout, const Track& track,
                         double steady_skip_mm);

}  // namespace magnav::metric_sets
