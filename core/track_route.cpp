#include "core/track_route.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace magnav {

std::vector<PieceSpec> piece_specs_between(const Track& track, double s0, double s1) {
  std::vector<PieceSpec> out;
  for (const TrackPiece& p : track.pieces) {
    if (p.kind == PieceKind::vertex) {
      if (p.s_start_mm > s0 && p.s_start_mm <= s1) out.push_back({PieceKind::vertex, 0.0, p.turn_rad});
      continue;
    }
    const double a = std::max(s0, p.s_start_mm), b = std::min(s1, p.s_end_mm);
    if (b - a <= 1e-9) continue;
    const double share = (b - a) / (p.s_end_mm - p.s_start_mm);
    out.push_back({p.kind, b - a, p.kind == PieceKind::arc ? p.turn_rad * share : 0.0});
  }
  return out;
}

const TrackBranch* find_branch(const Track& track, const std::string& name) {
  for (const TrackBranch& b : track.branches)
    if (b.name == name) return &b;
  return nullptr;
}

BranchApart branch_apart(const TrackBranch& b, const Track& main) {
  const double gap = kApartLineWidths * main.line_width_mm, L = b.path.length_mm;
  constexpr double kStep = 2.0;
  const auto apart = [&](double s) {
    return distance_to_centreline_mm(main, track_pose_at(b.path, s).position) >= gap;
  };
  BranchApart a{L / 2, L / 2};
  for (double s = 0.0; s <= L; s += kStep) {
    if (apart(s)) {
      a.after_fork_mm = s;
      break;
    }
  }
  for (double s = L; s >= 0.0; s -= kStep) {
    if (apart(s)) {
      a.before_merge_mm = s;
      break;
    }
  }
  return a;
}

std::vector<const TrackBranch*> branches_in_order(const Track& track) {
  std::vector<const TrackBranch*> out;
  for (const TrackBranch& b : track.branches) out.push_back(&b);
  std::stable_sort(out.begin(), out.end(),
                   [](const TrackBranch* a, const TrackBranch* b) { return a->from_s_mm < b->from_s_mm; });
  return out;
}

Track route_track(const Track& track, const std::vector<std::string>& taken) {
  for (const std::string& name : taken)
    if (!find_branch(track, name))
      throw InputError(track.name + ": the route takes branch '" + name + "', which the track does not have");
  const auto is_taken = [&](const TrackBranch& b) {
    return std::find(taken.begin(), taken.end(), b.name) != taken.end();
  };

  // Along the main line from s, fork by fork; each stretch kept as (source, s0, s1) so that
  // the main line's regions and tags can be carried to the route's arc length.
  struct Stretch {
    const Track* along;
    const std::string* branch;  // nullptr: the main line
    double s0, s1;
  };
  std::vector<Stretch> stretches;
  double s = 0.0;
  bool ended = false;
  for (const TrackBranch* b : branches_in_order(track)) {
    if (b->from_s_mm < s || !is_taken(*b)) continue;  // behind us (inside a bypass), or not taken
    stretches.push_back({&track, nullptr, s, b->from_s_mm});
    stretches.push_back({&b->path, &b->name, 0.0, b->path.length_mm});
    if (!b->merges()) {
      ended = true;
      break;
    }
    s = b->to_s_mm;
  }
  if (!ended) stretches.push_back({&track, nullptr, s, track.length_mm});

  std::vector<PieceSpec> specs;
  Track route;
  double route_s = 0.0;
  const double w = track.line_width_mm;
  std::vector<TrackRegion> junctions;
  std::vector<BranchApart> apart;  // of each branch, in track.branches' order
  for (const TrackBranch& b : track.branches) apart.push_back(branch_apart(b, track));
  for (const Stretch& st : stretches) {
    if (st.s1 - st.s0 <= 1e-9) continue;
    const std::vector<PieceSpec> part = piece_specs_between(*st.along, st.s0, st.s1);
    specs.insert(specs.end(), part.begin(), part.end());
    const double offset = route_s - st.s0;
    if (!st.branch) {
      for (const TrackRegion& r : track.regions)
        if (r.s_start_mm >= st.s0 && r.s_end_mm <= st.s1)
          route.regions.push_back({r.name, r.kind, r.s_start_mm + offset, r.s_end_mm + offset, r.shape});
      // Forks and merges of branches not taken, passed on the main line.
      for (std::size_t k = 0; k < track.branches.size(); ++k) {
        const TrackBranch& b = track.branches[k];
        const BranchApart& a = apart[k];
        if (b.from_s_mm >= st.s0 && b.from_s_mm < st.s1) {
          junctions.push_back({"fork " + b.name,
                               RegionKind::junction,
                               b.from_s_mm - w + offset,
                               b.from_s_mm + a.after_fork_mm + offset,
                               {}});
        }
        if (b.merges() && b.to_s_mm > st.s0 && b.to_s_mm <= st.s1) {
          junctions.push_back({"merge " + b.name,
                               RegionKind::junction,
                               b.to_s_mm - (b.path.length_mm - a.before_merge_mm) + offset,
                               b.to_s_mm + w + offset,
                               {}});
        }
      }
    } else {
      const TrackBranch& b = *find_branch(track, *st.branch);
      const BranchApart& a = apart[static_cast<std::size_t>(&b - track.branches.data())];
      route.regions.push_back({"branch " + b.name, RegionKind::branch, route_s, route_s + b.path.length_mm, {}});
      junctions.push_back({"fork " + b.name, RegionKind::junction, route_s - w, route_s + a.after_fork_mm, {}});
      if (b.merges()) {
        junctions.push_back(
            {"merge " + b.name, RegionKind::junction, route_s + a.before_merge_mm, route_s + b.path.length_mm + w, {}});
      }
    }
    for (const TrackTag& t : track.tags) {
      const bool here = st.branch ? t.branch == *st.branch : t.branch.empty();
      if (here && t.at_s_mm >= st.s0 && t.at_s_mm <= st.s1)
        route.tags.push_back({t.id, "", t.at_s_mm + offset, t.position});
    }
    route_s += st.s1 - st.s0;
  }
  // Junction regions cut to the route (a fork at its start, a merge at its end).
  for (TrackRegion& r : junctions) {
    r.s_start_mm = std::max(0.0, r.s_start_mm), r.s_end_mm = std::min(route_s, r.s_end_mm);
    if (r.s_end_mm > r.s_start_mm) route.regions.push_back(r);
  }
  std::stable_sort(route.regions.begin(), route.regions.end(),
                   [](const TrackRegion& a, const TrackRegion& b) { return a.s_start_mm < b.s_start_mm; });
  const std::vector<TrackRegion> regions = route.regions;
  const std::vector<TrackTag> tags = route.tags;
  route = build_track(track.name + " via " + (taken.empty() ? std::string("the main line") : taken.front()),
                      track.start, specs);
  for (std::size_t i = 1; i < taken.size(); ++i) route.name += ", " + taken[i];
  route.regions = regions;
  route.tags = tags;
  route.line_width_mm = track.line_width_mm;
  route.ambient_lux = track.ambient_lux;
  route.light_zones = track.light_zones;
  return route;
}

Track track_up_to(const Track& track, double s_mm) {
  Track out = build_track(track.name, track.start, piece_specs_between(track, 0.0, s_mm));
  for (const TrackRegion& r : track.regions) {
    if (r.s_end_mm <= s_mm) {
      out.regions.push_back(r);
    } else if (r.s_start_mm < s_mm && (r.kind == RegionKind::branch || r.kind == RegionKind::junction)) {
      out.regions.push_back({r.name, r.kind, r.s_start_mm, s_mm, r.shape});  // a branch driven up to the stop
    }
  }
  for (const TrackTag& t : track.tags)
    if (t.at_s_mm <= s_mm) out.tags.push_back(t);
  out.line_width_mm = track.line_width_mm;
  out.ambient_lux = track.ambient_lux;
  out.light_zones = track.light_zones;
  return out;
}

}  // namespace magnav
