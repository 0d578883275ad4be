// Tracks with junctions: the main line, branches that fork off it (and end, or merge back
// into it), and RFID tags along them. A route is which branches are taken; the route's
// own layout is an ordinary Track, so everything that scores a run along a track scores
// it along the route it actually drove.
#pragma once

#include <string>
#include <vector>

#include "core/track.hpp"

namespace magnav {

// The pieces of `track` between arc lengths s0 and s1 (0 <= s0 < s1 <= length), pieces cut
// where the interval cuts them: a vertex is taken when s0 < its s <= s1 (its turn belongs
// to the layout arriving there).
std::vector<PieceSpec> piece_specs_between(const Track& track, double s0_mm, double s1_mm);

// The branch of that name, or nullptr.
const TrackBranch* find_branch(const Track& track, const std::string& name);

// The route through the junctions: along the main line, at each fork onto the branch when
// its name is in `taken` (then back onto the main line where it merges, or to its end),
// else straight on. The route's regions are the main line's that it keeps whole, a
// "branch NAME" region (kind branch) over each branch it takes, and a junction region at
// each fork and merge it passes ("fork NAME", "merge NAME"): from one line width before the
// fork to where the branch lies apart (branch_apart), and from where it last lies apart to
// one line width past the merge. Its tags are those it passes, at the route's arc length.
// Throws InputError naming an unknown branch.
Track route_track(const Track& track, const std::vector<std::string>& taken);

// The track up to arc length s (a route that ends at a stop tag): regions that end by then
// (a branch or junction region it cuts, up to s), tags up to it; an open track.
Track track_up_to(const Track& track, double s_mm);

// How far a second strip reaches: a branch counts as apart from the main line where it lies
// this many line widths from it (the Hall array's half-width is about two: the robot sees
// one strip from there on).
inline constexpr double kApartLineWidths = 3.0;

// Arc length along a branch where it first lies kApartLineWidths line widths from `main`
// (from its fork), and where it last does (before its merge); the branch's middle when it
// never gets that far.
struct BranchApart {
  double after_fork_mm = 0.0, before_merge_mm = 0.0;
};
BranchApart branch_apart(const TrackBranch& b, const Track& main);

// The branches a route takes in the order it meets them, from the main line's start.
std::vector<const TrackBranch*> branches_in_order(const Track& track);

}  // namespace magnav
