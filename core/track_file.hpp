// A track from a file, whichever form it takes: a JSON track (track_json.hpp) or a .csv
// course of points (track_points.hpp).
#pragma once

#include <string>

#include "core/segment_rule.hpp"
#include "core/track.hpp"
#include "core/track_points.hpp"

namespace magnav {

// Throws InputError naming the file (and JSON path or CSV line) of the first problem found.
// A track that declares no regions (neither `regions` nor `region_rule`) and has no
// junctions is segmented from its curvature by `segments`. `course.closed` is for a course
// of points only: a JSON track says "closed" itself.
Track load_track_file(const std::string& path, const SegmentRule& segments = {}, const CourseOptions& course = {});

}  // namespace magnav
