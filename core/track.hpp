// Track geometry: a centreline of straights, sharp vertices and circular arcs laid end to
// end from a start pose, with metric regions and light zones along it. A Track is
// immutable once built; every query is a pure function of (track, arguments).
//
// Arc length s runs from 0 at the start pose to length_mm at the end. Lateral offsets are
// signed, positive to the LEFT of the direction of travel.
#pragma once

#include <cstddef>
#include <iterator>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry.hpp"
#include "core/segment_rule.hpp"

namespace magnav {

enum class PieceKind { straight, vertex, arc };
// junction: where a fork or a merge puts a second strip under the sensors; branch: the
// stretch of a route along a branch (tracks with junctions; route_track lays both out);
// corner: a large heading change in a short length, found from a track's curvature
// (track_segments.hpp) on a track that declares no regions.
enum class RegionKind { straight, turn90, light_zone, curve, junction, branch, corner };
inline constexpr RegionKind kRegionKinds[] = {RegionKind::straight, RegionKind::turn90,   RegionKind::light_zone,
                                              RegionKind::curve,    RegionKind::junction, RegionKind::branch,
                                              RegionKind::corner};
inline constexpr std::size_t kRegionKindCount = std::size(kRegionKinds);

const char* piece_kind_name(PieceKind k);
const char* region_kind_name(RegionKind k);
// The inverse of region_kind_name; nullopt for a name that is not a kind.
std::optional<RegionKind> region_kind_from_name(std::string_view name);

// What a track file declares for one piece, before it is laid out.
struct PieceSpec {
  PieceKind kind = PieceKind::straight;
  double length_mm = 0.0;  // straight and arc
  double turn_rad = 0.0;   // vertex and arc: signed, left positive
};

// One laid-out piece. A vertex has zero length: it only turns the heading.
struct TrackPiece {
  PieceKind kind = PieceKind::straight;
  double s_start_mm = 0.0;
  double s_end_mm = 0.0;
  Pose2 start;             // pose entering the piece
  double turn_rad = 0.0;   // signed heading change over the piece
  double radius_mm = 0.0;  // arc only
  // Derived by build_track, so that queries need no trigonometry on straights:
  Vec2 start_dir;     // unit tangent entering the piece
  Vec2 end_dir;       // unit tangent leaving it
  Vec2 centre;        // arc only: the circle's centre
  Vec2 end_position;  // where the piece ends
  Vec2 bound_centre;  // every point of the piece lies within bound_radius_mm of it
  double bound_radius_mm = 0.0;
};

// The line's shape over a region, where it is known: how far it turns in all (signed,
// left positive) and, for a curve, its mean radius (length / |turn|).
struct RegionShape {
  std::optional<double> turn_deg, radius_mm;
};

struct TrackRegion {
  std::string name;
  RegionKind kind = RegionKind::straight;
  double s_start_mm = 0.0;
  double s_end_mm = 0.0;
  RegionShape shape;
};

// Where a track's regions came from: listed in its file, laid out by its region_rule, or
// found from its curvature (no regions declared: track_segments.hpp).
enum class RegionSource { declared, rule, curvature };
const char* region_source_name(RegionSource s);

// A disc of light on the floor: full `lux` inside, ambient outside, blended over a soft
// edge of width edge_mm centred on the radius.
struct LightZone {
  std::string name;
  Vec2 centre;
  double radius_mm = 0.0;
  double lux = 0.0;
  double edge_mm = 0.0;
};

struct TrackBranch;

// An RFID tag on the floor: an id, where it lies along the main line or a branch, and
// its floor position.
struct TrackTag {
  int id = 0;
  std::string branch;  // empty: on the main line
  double at_s_mm = 0.0;
  Vec2 position;
};

struct Track {
  std::string name;
  Pose2 start;
  // A loop: the layout ends where it starts, arc length runs on across the start line
  // (lap after lap) and the track has no ends.
  bool closed = false;
  double line_width_mm = 15.0;
  double ambient_lux = 500.0;
  double length_mm = 0.0;
  std::vector<TrackPiece> pieces;
  std::vector<TrackRegion> regions;
  RegionSource regions_from = RegionSource::declared;
  // regions_from == curvature: the rule they were found by (track_segments.hpp).
  std::optional<SegmentRule> segment_rule;
  std::vector<LightZone> light_zones;
  // Junctions (track_route.hpp): strips that fork off this line and end, or merge back
  // into it; the tags that mark places along them.
  std::vector<TrackBranch> branches;
  std::vector<TrackTag> tags;
  // What loading the file fixed and the user should hear ("FILE: point 5 repeats the one
  // before it (dropped)"), one line each.
  std::vector<std::string> load_notes;
};

// A strip that forks off the main line at from_s_mm (leaving along the main line's heading
// there) and either ends or merges back into the main line at to_s_mm. Its own layout, in
// its own arc length, is `path`.
struct TrackBranch {
  std::string name;
  double from_s_mm = 0.0;
  double to_s_mm = -1.0;  // < 0: the branch ends (a spur)
  Track path;
  bool merges() const { return to_s_mm >= 0.0; }
};

// Lays the pieces out end to end from `start`. Regions and light zones are left empty; the
// track is open (closed is set by the caller once the layout is checked to close).
Track build_track(const std::string& name, Pose2 start, const std::vector<PieceSpec>& pieces);

// A polyline's points with each point that repeats the one before it (within a micrometre)
// dropped; `repeated` holds the dropped points' indices in the given list.
struct DistinctPoints {
  std::vector<Vec2> points;
  std::vector<std::size_t> repeated;
};
DistinctPoints distinct_points(std::span<const Vec2> given);
// "point 5 repeats the one before it (dropped)", or "3 points repeat the one before them
// (dropped): 5, 9, 12": the indices of distinct_points, numbered from 1.
std::string repeated_points_note(const std::vector<std::size_t>& repeated);

// Straights joined by vertices through distinct `points`, the first leaving along
// heading_rad. A polyline that turns back on itself has no layout: turns_back_at is then
// the point (numbered from 0) where it does, and `pieces` stops there.
struct PolylinePieces {
  std::vector<PieceSpec> pieces;
  std::optional<std::size_t> turns_back_at;
};
PolylinePieces polyline_pieces(std::span<const Vec2> points, double heading_rad);

// Why a layout meant as a loop is not one: it ends more than 1 mm from its start or more
// than 0.1 degrees off its start heading ("the layout ends 3.0 mm from its start and 0.00
// degrees off its heading (...)"); nullopt when it closes.
std::optional<std::string> loop_closure_fault(const Track& track);

// Whether arc length s (within the lap) lies in a region: [start, end), so that a sample on
// a boundary belongs to one region only; the track's end belongs to the region ending there.
inline bool window_holds(double s_mm, double lo_mm, double hi_mm, double track_length_mm) {
  return s_mm >= lo_mm && (s_mm < hi_mm || (hi_mm >= track_length_mm && s_mm <= hi_mm));
}
inline bool region_holds(const TrackRegion& r, double s_mm, double track_length_mm) {
  return window_holds(s_mm, r.s_start_mm, r.s_end_mm, track_length_mm);
}

// Pose on the centreline at arc length s (clamped to [0, length]). At a vertex the
// heading is the one after the turn.
Pose2 track_pose_at(const Track& track, double s_mm);

struct TrackProjection {
  double s_mm = 0.0;         // arc length of the closest centreline point
  double lateral_mm = 0.0;   // signed offset of the point, left positive
  double distance_mm = 0.0;  // |lateral_mm|
  int piece = -1;            // index of the piece the closest point lies on
  // The line's heading there (at a corner vertex, the outgoing leg's, as track_pose_at).
  double heading_rad = 0.0;
  bool at_window_edge = false;  // near-projection: the closest point was cut by the window
  // The offset from the closest point to p along the line's tangent there: 0 (to rounding)
  // wherever the closest point is a true foot of the perpendicular, which it is inside a
  // piece unless a window cut it short. NaN where the normal is a fan: at a vertex and at a
  // piece's own end (where the next piece may leave at an angle).
  double along_mm = 0.0;
  // Open track: how far the point lies along the line beyond its start (< 0) or its end
  // (> 0), when the closest point is that end; 0 when the point is beside the line.
  double beyond_end_mm = 0.0;
  // project_following: how many times the window was doubled before the closest point lay
  // inside it (0: the first window held it).
  int widenings = 0;
};

// Closest centreline point over the whole track. Past either end of an open track the end
// point is the closest point (the line, and a magnetic strip, stop there).
TrackProjection project_to_track(const Track& track, Vec2 p);

// Closest centreline point with s restricted to [s_lo_mm, s_hi_mm]: a tracker that knows
// where it was uses this so that a point near a sharp corner or a crossing cannot snap
// onto a distant piece of the track. On a closed track the window may run across the
// start line and s counts on over laps (s_mm lies in the window, not in [0, length)).
TrackProjection project_to_track_near(const Track& track, Vec2 p, double s_lo_mm, double s_hi_mm);

// The closest centreline point within reach_mm of arc length s_mm either way, for a tracker
// that knows where it was: the window is doubled until the closest point is not cut by
// it, so a point that moved farther along the line than the caller guessed (a robot backing
// up fast, a gap in a log) is found where it is, never at the window's edge. On an open
// track the widest window is the whole track; on a loop, one lap centred on s_mm.
// project_widening is its second part: the window of reach_mm has cut the closest point,
// or on a loop would be a lap or more wide (or s_mm or reach_mm is unusable: the whole
// track). Inline: the first window nearly always holds the closest point, and every
// sample of a pose log comes this way.
TrackProjection project_widening(const Track& track, Vec2 p, double s_mm, double reach_mm);
inline TrackProjection project_following(const Track& track, Vec2 p, double s_mm, double reach_mm) {
  if (std::isfinite(s_mm) && reach_mm > 0.0 && !(track.closed && 2.0 * reach_mm >= track.length_mm)) {
    const TrackProjection r = project_to_track_near(track, p, s_mm - reach_mm, s_mm + reach_mm);
    if (!r.at_window_edge) return r;
  }
  return project_widening(track, p, s_mm, reach_mm);
}

// Arc length on the track for s counted over laps: s mod length on a closed track,
// clamped to [0, length] on an open one.
double track_s_in_lap(const Track& track, double s_mm);

// Unsigned distance from p to the nearest point of the centreline (sensor models).
double distance_to_centreline_mm(const Track& track, Vec2 p);
// The same distance (the nearest of every piece's nearest point), starting from the piece
// *hint that was nearest last time: found first, its distance lets most pieces be skipped
// by their bounds. *hint is set to this point's nearest piece. For callers that ask again
// and again a little farther on (a sensor at each capture).
double distance_to_centreline_mm(const Track& track, Vec2 p, int& hint);

// Centreline points at most max_step_mm apart, for drawing.
std::vector<Vec2> track_polyline(const Track& track, double max_step_mm);

// Illuminance on the floor at p: ambient, raised inside each light zone.
double illuminance_lux(const Track& track, Vec2 p);

}  // namespace magnav
