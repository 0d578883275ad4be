#include "core/segment_rule.hpp"

namespace magnav {

std::span<const DeclaredField<SegmentRule>> segment_rule_fields() {
  using R = SegmentRule;
  using B = Bounds;
  static const DeclaredField<R> kFields[] = {
      {"segment_corner_turn_deg", "deg", B::closed(1.0, 180.0),
       "a corner turns at least this much ... (a track that declares no regions, segmented from its curvature)",
       field_of<R>(MAGNAV_MEMBER(corner_turn_deg))},
      {"segment_corner_length_mm", "mm", B::positive(), "... within this length",
       field_of<R>(MAGNAV_MEMBER(corner_length_mm))},
      {"segment_corner_before_mm", "mm", B::non_negative(), "a corner's segment starts this far before its turn",
       field_of<R>(MAGNAV_MEMBER(corner_before_mm))},
      {"segment_corner_after_mm", "mm", B::non_negative(), "... and ends this far after it (where the overshoot is)",
       field_of<R>(MAGNAV_MEMBER(corner_after_mm))},
      {"segment_straight_radius_mm", "mm", B::positive(), "bending less tightly than this radius is straight",
       field_of<R>(MAGNAV_MEMBER(straight_radius_mm))},
      {"segment_curve_turn_deg", "deg", B::non_negative(),
       "a curve turns at least this much in all, else it is part of the straight",
       field_of<R>(MAGNAV_MEMBER(curve_turn_deg))},
      {"segment_window_mm", "mm", B::non_negative(),
       "the curvature is averaged over this length (0: 100 mm, or 3 point spacings of a course of points where more)",
       field_of<R>(MAGNAV_MEMBER(window_mm))},
      {"segment_length_scale", "", B::non_negative(),
       "the four lengths above are multiplied by this (0: the line's width over 15 mm, at least 1)",
       field_of<R>(MAGNAV_MEMBER(length_scale))},
  };
  return kFields;
}

}  // namespace magnav
