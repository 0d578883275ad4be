// How a track that declares no regions is segmented from its curvature (the thresholds
// of track_segments.hpp), with each default's reason. Its own header: a Track records the
// rule its segments were found by.
#pragma once

#include <span>

#include "core/declared_field.hpp"

namespace magnav {

// The lengths below are for the paper's 15 mm strip: a course whose line is wider (a road
// of metres) has them scaled by length_scale, since each one's reason (the sensor array's
// width, the robot's look-ahead, the turn window) grows with the vehicle its line is for.
struct SegmentRule {
  // A turn this large within this length is a corner: 45 degrees is half the paper's
  // 90-degree corners; 40 mm is about the Hall array's width (five sensors 9 mm apart,
  // 36 mm end to end), so the whole turn passes under the sensors at once.
  double corner_turn_deg = 45.0;
  double corner_length_mm = 40.0;
  // The corner's region: the paper track's turn window (50 mm before the vertex, 150 after).
  double corner_before_mm = 50.0;
  double corner_after_mm = 150.0;
  // Bending less than this radius is straight: at 2 m the line leaves its tangent by
  // 1.6 mm over the paper robot's 80 mm look-ahead, a tenth of its 15 mm line.
  double straight_radius_mm = 2000.0;
  // A bend that turns less than this in all stays part of the straight around it (a kink
  // in a course's points, a slight drift of a taped line).
  double curve_turn_deg = 15.0;
  // The curvature is averaged over this length: a course's points up to this far apart
  // read as one continuous curve, and their noise averages out (0.3 mm of noise in points
  // 15 mm apart bends the average by 1/2500 mm, under the straight's 1/2000). 0: from the
  // course (window_for_course_mm), as recorded in the track's segment_rule.
  double window_mm = 0.0;
  // What the four lengths above are multiplied by. 0: from the course, its line's width
  // over the strip's 15 mm, at least 1 (a 12 m road: 800; the strip itself: 1). The
  // track's segment_rule records the lengths as used, scaled, and a scale of 1.
  double length_scale = 0.0;
};

// The width of line the rule's lengths are written for (the paper's strip).
inline constexpr double kSegmentRuleLineWidthMm = 15.0;

// The window a course is segmented by when none is given: 100 mm, or three of its points'
// median spacing where that is more, so that each window averages the turns of at least
// three points (one kink is then a third of a bend, not a corner cut at a vertex). A
// stated estimate, declared from the geometry; a course of pieces, with no spacing of
// points, has the 100 mm.
inline constexpr double kSegmentWindowMm = 100.0;
inline double window_for_course_mm(double median_point_spacing_mm) {
  return median_point_spacing_mm * 3.0 > kSegmentWindowMm ? median_point_spacing_mm * 3.0 : kSegmentWindowMm;
}

// The rule's thresholds by name, declared once (declared_field.hpp) for the CLI
// (`--segment-corner-turn-deg` of track info and analyze), Python (`segment_corner_turn_deg=`)
// and docs/options.md.
std::span<const DeclaredField<SegmentRule>> segment_rule_fields();

}  // namespace magnav
