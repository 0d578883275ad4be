// Segments of a track that declares no regions (a user's own course, often a CSV of points),
// found from the line's curvature so that every course gets deviation per segment:
//
//   corner   the heading turns by at least corner_turn_deg within corner_length_mm (a sharp
//            vertex, a tight fillet, a chamfer of two vertices; a curve tighter than
//            corner_length_mm / corner_turn_deg, 51 mm by default, is a corner too); its
//            region runs from corner_before_mm before the turn to corner_after_mm after it,
//            where a line follower's overshoot is;
//   curve    the line bends more tightly than straight_radius_mm and turns by at least
//            curve_turn_deg in all; split where it changes direction (an S-bend is two);
//            its shape: the turn and the mean radius (length / |turn|);
//   straight the rest, outside the light zones (which are regions of their own, as in
//            region_rule.hpp).
//
// The curvature is the heading's change over window_mm, so a course sampled every few
// millimetres or every few centimetres, or with noise in its points, reads as the same
// curve, and a curve's ends are found where that average falls to half the curve's. Every
// default is declared from the robot's geometry and the paper's windows (docs/analysis.md),
// not fitted to any result. The segments tile the track in order of s; the light zones lie
// over them.
#pragma once

#include <vector>

#include "core/segment_rule.hpp"
#include "core/track.hpp"

namespace magnav {

// The segments of `track` by `rule` (named "corner 1", "curve 1", "straight 1", ...,
// numbered by kind in order of s, and "light zone" per light zone), with their shapes.
// On a loop, a segment that runs across the start line is cut there.
std::vector<TrackRegion> segments_from_curvature(const Track& track, const SegmentRule& rule);

// The track's regions anew from its curvature by `rule` (its lengths scaled by the line's
// width over 15 mm unless rule.length_scale says otherwise; a window of 100 mm unless it
// gives one): regions_from = curvature, and segment_rule the rule as used.
void segment_by_curvature(Track& track, const SegmentRule& rule);

}  // namespace magnav
