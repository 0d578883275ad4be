#include "analysis/set_membership.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace magnav::metric_sets {

SetLayout layout_of_sets(const AlignedRun& run, const Track& track, std::size_t end) {
  SetLayout layout;
  layout.regions = track.regions.size();
  if (!track.closed) return layout;
  int lo = 1 << 30, hi = -(1 << 30);
  for (std::size_t i = 0; i < end; ++i) {
    if (run.place[i] == Placement::on_track) lo = std::min(lo, run.lap[i]), hi = std::max(hi, run.lap[i]);
  }
  if (lo <= hi) layout.first_lap = lo, layout.laps = static_cast<std::size_t>(hi - lo + 1);
  return layout;
}

Membership membership_of(const AlignedRun& run, std::size_t end, const SetLayout& layout, const Track& track,
                         double steady_skip_mm) {
  Membership m;
  m.list_begin.push_back(0);
  std::map<std::vector<uint32_t>, uint32_t> known;
  std::vector<uint32_t> list, previous;
  uint32_t previous_k = UINT32_MAX;  // the last list worked out
  const double L = track.length_mm;
  // Every test below is of s_lap against a region's start, its steady start or its end, so
  // between two neighbouring such points (and within one lap) the list stays the same: a
  // sample strictly inside the previous one's cell takes its list without the tests.
  std::vector<double> edges;
  for (const TrackRegion& reg : track.regions) {
    edges.insert(edges.end(), {reg.s_start_mm, reg.s_start_mm + steady_skip_mm, reg.s_end_mm});
  }
  std::sort(edges.begin(), edges.end());
  double cell_lo = 0.0, cell_hi = 0.0;  // empty: no cell yet
  int cell_lap = 0;
  const auto join = [&](std::size_t i, uint32_t k) {
    if (!m.runs.empty() && m.runs.back().stop == i && m.runs.back().list == k) {
      ++m.runs.back().stop;
    } else {
      m.runs.push_back({i, i + 1, k});
    }
  };
  for (std::size_t i = 0; i < end; ++i) {
    if (run.place[i] != Placement::on_track) continue;
    const int lap = run.lap[i];
    const double s_lap = run.s_in_lap_mm(i);
    if (previous_k != UINT32_MAX && lap == cell_lap && s_lap > cell_lo && s_lap < cell_hi) {
      join(i, previous_k);
      continue;
    }
    const auto at_or_above = std::lower_bound(edges.begin(), edges.end(), s_lap);
    const bool on_edge = at_or_above != edges.end() && *at_or_above == s_lap;
    cell_lo = on_edge ? s_lap : at_or_above == edges.begin() ? -INFINITY : *(at_or_above - 1);
    cell_hi = on_edge ? s_lap : at_or_above == edges.end() ? INFINITY : *at_or_above;
    cell_lap = lap;
    list.clear();
    const auto add = [&](std::size_t set) { list.push_back(static_cast<uint32_t>(set)); };
    add(layout.overall());
    if (track.closed) add(layout.lap(lap));
    // Kinds once each, however many regions of the kind hold the sample.
    bool kind_in[kRegionKindCount] = {};
    for (std::size_t r = 0; r < track.regions.size(); ++r) {
      const TrackRegion& reg = track.regions[r];
      const std::size_t kind = static_cast<std::size_t>(reg.kind);
      if (region_holds(reg, s_lap, L)) add(layout.region(lap, r)), kind_in[kind] = true;
      if (window_holds(s_lap, reg.s_start_mm + steady_skip_mm, reg.s_end_mm, L)) add(layout.region_steady(lap, r));
    }
    for (std::size_t kind = 0; kind < kRegionKindCount; ++kind) {
      if (kind_in[kind]) add(layout.kind(kind));
    }
    if (previous_k == UINT32_MAX || list != previous) {
      const auto [at, fresh] = known.try_emplace(list, static_cast<uint32_t>(known.size()));
      if (fresh) {
        m.entries.insert(m.entries.end(), list.begin(), list.end());
        m.list_begin.push_back(static_cast<uint32_t>(m.entries.size()));
      }
      previous_k = at->second;
      previous = list;
    }
    join(i, previous_k);
  }
  return m;
}

}  // namespace magnav::metric_sets
