// Track files (JSON): loading with validation, and the summary `magnav track info` prints.
// The format is described in docs/formats.md ("Track files").
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/declared_field.hpp"
#include "core/track.hpp"
#include "core/track_segments.hpp"

namespace magnav {

// What a course does not say itself, given by its user (`closed`, `line_width_mm`).
struct CourseOptions {
  bool closed = false;                  // a course of points: a loop, though its last point is not its first
  std::optional<double> line_width_mm;  // the line's width (else a JSON track's own, 15 mm for points)
};
// CourseOptions by name (declared_field.hpp): `--closed`, `--line-width-mm`; `closed=`, ...
std::span<const DeclaredField<CourseOptions>> course_option_fields();

// Throws InputError naming the file and JSON path of the first problem found. A .csv file
// is a path of points (columns x_mm, y_mm or x_m, y_m): one polyline, a loop when its last
// point is back at its first. A track that declares no regions (neither `regions` nor
// `region_rule`) and has no junctions is segmented from its curvature by `segments`.
Track load_track_file(const std::string& path, const SegmentRule& segments = {}, const CourseOptions& course = {});
Track track_from_points_csv(const std::string& path, const SegmentRule& segments = {},
                            const CourseOptions& course = {});
// A course of points (x, y in mm, in driving order): a polyline, a loop when its last point
// is back at its first (within 1 mm) or `course.closed` says so, its regions found from its
// curvature (over a window from its points' spacing, unless `segments` gives one). `source`
// names it in messages.
Track track_from_points(const std::vector<Vec2>& points, const std::string& name, const std::string& source,
                        const SegmentRule& segments = {}, const CourseOptions& course = {});
Track track_from_json(const nlohmann::json& doc, const std::string& source_name, const SegmentRule& segments = {});
// The track's regions anew from its curvature (regions_from = curvature).
void segment_by_curvature(Track& track, const SegmentRule& rule);

// length_mm, pieces (kind, s range, geometry), regions (with where they came from and
// their shapes) and light zones: the laid-out track (a scenario's identity holds it).
nlohmann::json track_layout_json(const Track& track);
// What `magnav track info` prints and Python's Track.info() returns: the layout and where
// the line crosses itself (crossings: x_mm, y_mm, s_first_mm, s_second_mm).
nlohmann::json track_info_json(const Track& track);
// One region: name, kind, s range, and turn_deg, direction, radius_mm where known.
nlohmann::json region_json(const TrackRegion& region);
// turn_deg, direction (left | right) and radius_mm into e, those that are known.
void add_region_shape(nlohmann::json& e, const RegionShape& shape);

}  // namespace magnav
