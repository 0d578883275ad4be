// Track files (JSON): loading with validation, and the summary `magnav track info` prints.
// The format is described in README.md ("Track files").
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/track.hpp"

namespace magnav {

// Throws InputError naming the file and JSON path of the first problem found. A .csv file
// is a path of points (columns x_mm, y_mm or x_m, y_m): one polyline, a loop when its last
// point is back at its first.
Track load_track_file(const std::string& path);
Track track_from_points_csv(const std::string& path);
Track track_from_json(const nlohmann::json& doc, const std::string& source_name);

// length_mm, pieces (kind, s range, geometry), regions and light zones.
nlohmann::json track_info_json(const Track& track);

}  // namespace magnav
