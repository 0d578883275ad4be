// How a track that declares no regions is segmented from its curvature (the thresholds
// of track_segments.hpp), with each default's reason. Its own header: a Track records the
// rule its segments were found by.
#pragma once

#include "core/bounds.hpp"

namespace magnav {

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
};

// The window a course is segmented by when none is given: 100 mm, or three of its points'
// median spacing where that is more, so that each window averages the turns of at least
// three points (one kink is then a third of a bend, not a corner cut at a vertex). A
// stated estimate, declared from the geometry; a course of pieces, with no spacing of
// points, has the 100 mm.
inline constexpr double kSegmentWindowMm = 100.0;
inline double window_for_course_mm(double median_point_spacing_mm) {
  return median_point_spacing_mm * 3.0 > kSegmentWindowMm ? median_point_spacing_mm * 3.0 : kSegmentWindowMm;
}

// The rule's thresholds by name, declared once for the CLI (`--segment-corner-turn-deg` of
// track info and analyze) and Python (`segment_corner_turn_deg=`): the name (the flag is it
// with '-' for '_'), what it means and its bounds.
struct SegmentRuleOption {
  const char* name;
  const char* help;
  Bounds bounds;
  double SegmentRule::*field;
};
inline constexpr SegmentRuleOption kSegmentRuleOptions[] = {
    {"segment_corner_turn_deg",
     "a corner turns at least this much ... (a track that declares no regions, segmented from its curvature)",
     Bounds::closed(1.0, 180.0), &SegmentRule::corner_turn_deg},
    {"segment_corner_length_mm", "... within this length", Bounds::positive(), &SegmentRule::corner_length_mm},
    {"segment_corner_before_mm", "a corner's segment starts this far before its turn", Bounds::non_negative(),
     &SegmentRule::corner_before_mm},
    {"segment_corner_after_mm", "... and ends this far after it (where the overshoot is)", Bounds::non_negative(),
     &SegmentRule::corner_after_mm},
    {"segment_straight_radius_mm", "bending less tightly than this radius is straight", Bounds::positive(),
     &SegmentRule::straight_radius_mm},
    {"segment_curve_turn_deg", "a curve turns at least this much in all, else it is part of the straight",
     Bounds::non_negative(), &SegmentRule::curve_turn_deg},
    {"segment_window_mm",
     "the curvature is averaged over this length (0: 100 mm, or 3 point spacings of a course of points where more)",
     Bounds::non_negative(), &SegmentRule::window_mm},
};

}  // namespace magnav
