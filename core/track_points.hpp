// A course given as points (a CSV of x, y in driving order, or a list from Python): laid
// out as one polyline of straights and vertices, a loop when it comes back to its first
// point or its user says so. The CSV form is described in docs/formats.md ("Courses of
// points").
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/declared_field.hpp"
#include "core/segment_rule.hpp"
#include "core/track.hpp"

namespace magnav {

// What a course does not say itself, given by its user (`closed`, `line_width_mm`).
struct CourseOptions {
  bool closed = false;                  // a course of points: a loop, though its last point is not its first
  std::optional<double> line_width_mm;  // the line's width (else a JSON track's own, 15 mm for points)
};
// CourseOptions by name (declared_field.hpp): `--closed`, `--line-width-mm`; `closed=`, ...
std::span<const DeclaredField<CourseOptions>> course_option_fields();

// A course of points (x, y in mm, in driving order): a polyline, a loop when its last point
// is back at its first (within 1 mm) or `course.closed` says so, its regions found from its
// curvature (over a window from its points' spacing, unless `segments` gives one). `source`
// names it in messages (InputError).
Track track_from_points(const std::vector<Vec2>& points, const std::string& name, const std::string& source,
                        const SegmentRule& segments = {}, const CourseOptions& course = {});
// The same from a CSV with columns x_mm, y_mm (or x_m, y_m), named after the file.
Track track_from_points_csv(const std::string& path, const SegmentRule& segments = {},
                            const CourseOptions& course = {});

}  // namespace magnav
