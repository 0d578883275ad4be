#include "core/track_points.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/telemetry.hpp"
#include "core/track_segments.hpp"

namespace magnav {

namespace {

// The median distance between consecutive points (at least two).
double median_spacing_mm(const std::vector<Vec2>& pts) {
  std::vector<double> spacing;
  for (std::size_t i = 1; i < pts.size(); ++i) spacing.push_back(norm(pts[i] - pts[i - 1]));
  std::nth_element(spacing.begin(), spacing.begin() + static_cast<std::ptrdiff_t>(spacing.size() / 2), spacing.end());
  return spacing[spacing.size() / 2];
}

}  // namespace

std::span<const DeclaredField<CourseOptions>> course_option_fields() {
  using C = CourseOptions;
  static const DeclaredField<C> kFields[] = {
      {"closed",
       "",
       {},
       "a CSV course is a loop, though its last point is not its first",
       field_of<C>(MAGNAV_MEMBER(closed))},
      {"line_width_mm", "mm", Bounds::positive(),
       "the line's width (a JSON track's own line_width_mm otherwise, 15 for a CSV course)",
       field_of<C>(MAGNAV_MEMBER(line_width_mm))},
  };
  return kFields;
}

Track track_from_points(const std::vector<Vec2>& points, const std::string& name, const std::string& source,
                        const SegmentRule& given_segments, const CourseOptions& course) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x_mm) || !std::isfinite(points[i].y_mm)) {
      throw InputError(source + ": point " + std::to_string(i + 1) + " has no x or y");
    }
  }
  DistinctPoints distinct = distinct_points(points);
  std::vector<Vec2>& pts = distinct.points;
  if (pts.size() < 2) {
    throw InputError(source + format(": a track of points needs at least two distinct points (got %zu of %zu)",
                                     pts.size(), points.size()));
  }
  // Declared a loop: back to its first point by one more segment.
  if (course.closed && pts.size() >= 3 && norm(pts.back() - pts.front()) > 1.0) pts.push_back(pts.front());
  // Back to its first point (within 1 mm): a loop, closed by a last segment and a corner.
  const bool closed = pts.size() > 3 && norm(pts.back() - pts.front()) <= 1.0;
  if (course.closed && !closed) {
    throw InputError(source + ": `closed`: a loop needs at least three distinct points (got " +
                     std::to_string(pts.size()) + ")");
  }
  SegmentRule segments = given_segments;
  if (segments.window_mm <= 0.0) segments.window_mm = window_for_course_mm(median_spacing_mm(pts));
  if (closed) pts.back() = pts.front();

  const Pose2 start = {pts[0], std::atan2(pts[1].y_mm - pts[0].y_mm, pts[1].x_mm - pts[0].x_mm)};
  PolylinePieces laid = polyline_pieces(pts, start.heading_rad);
  if (laid.turns_back_at) {
    std::size_t at = *laid.turns_back_at;  // in the given points, numbered from 1
    for (std::size_t r : distinct.repeated) at += r <= at ? 1 : 0;
    throw InputError(source + format(": the line turns back on itself at point %zu", at + 1));
  }
  if (closed) {
    // Turn onto the start heading at the start point, so that the loop has no kink the
    // projection would miss. The heading reached is the sum of the turns, as laid out.
    double end_heading_rad = start.heading_rad;
    for (const PieceSpec& p : laid.pieces) end_heading_rad += p.turn_rad;
    const double turn = wrap_angle_rad(start.heading_rad - end_heading_rad);
    if (std::abs(turn) > 1e-9) laid.pieces.push_back({PieceKind::vertex, 0.0, turn});
  }
  Track track = build_track(name, start, laid.pieces);
  if (closed) {
    if (const auto fault = loop_closure_fault(track)) throw InputError(source + ": /closed: " + *fault);
    track.closed = true;
  }
  if (!distinct.repeated.empty()) track.load_notes.push_back(source + ": " + repeated_points_note(distinct.repeated));
  track.line_width_mm = course.line_width_mm.value_or(15.0);
  segment_by_curvature(track, segments);
  return track;
}

Track track_from_points_csv(const std::string& path, const SegmentRule& segments, const CourseOptions& course) {
  TelemetryReadOptions xy = TelemetryReadOptions::contract_only();
  xy.require_time = false;
  const TelemetryTable t = read_telemetry_csv(path, xy);
  const auto* x = t.column(TelemetryColumn::x_mm);
  const auto* y = t.column(TelemetryColumn::y_mm);
  if (!x || !y) {
    throw InputError(path + ": a track of points needs columns x_mm and y_mm (or x_m and y_m); " +
                     found_columns_text(t.source_columns, t.names));
  }
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < x->size(); ++i) pts.push_back({(*x)[i], (*y)[i]});
  return track_from_points(pts, std::filesystem::path(path).stem().string(), path, segments, course);
}

}  // namespace magnav
