#include "core/track_file.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/json_parse.hpp"
#include "core/track_json.hpp"

namespace magnav {

Track load_track_file(const std::string& path, const SegmentRule& segments, const CourseOptions& course) {
  if (std::filesystem::path(path).extension() == ".csv") return track_from_points_csv(path, segments, course);
  if (course.closed) {
    throw InputError(path + ": `closed` is for a course of points (a CSV): a JSON track says \"closed\": true itself");
  }
  nlohmann::json doc = parse_json_file(path);
  if (course.line_width_mm && doc.is_object()) doc["line_width_mm"] = *course.line_width_mm;
  return track_from_json(doc, path, segments);
}

}  // namespace magnav
