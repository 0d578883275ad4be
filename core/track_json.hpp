// Track files (JSON): loading with validation, and the summary `magnav track info` prints.
// The format is described in docs/formats.md ("Track files").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/track.hpp"
#include "core/track_segments.hpp"

namespace magnav {

// Throws InputError naming the file and JSON path of the first problem found. A track that
// declares no regions (neither `regions` nor `region_rule`) and has no junctions is
// segmented from its curvature by `segments`.
Track track_from_json(const nlohmann::json& doc, const std::string& source_name, const SegmentRule& segments = {});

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
