#include "core/track.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/format.hpp"

namespace magnav {

const char* piece_kind_name(PieceKind k) {
  switch (k) {
    case PieceKind::straight:
      return "straight";
    case PieceKind::vertex:
      return "vertex";
    case PieceKind::arc:
      return "arc";
  }
  return "?";
}

const char* region_kind_name(RegionKind k) {
  switch (k) {
    case RegionKind::straight:
      return "straight";
    case RegionKind::turn90:
      return "turn90";
    case RegionKind::light_zone:
      return "light_zone";
    case RegionKind::curve:
      return "curve";
    case RegionKind::junction:
      return "junction";
    case RegionKind::branch:
      return "branch";
    case RegionKind::corner:
      return "corner";
  }
  return "?";
}

const char* region_source_name(RegionSource s) {
  switch (s) {
    case RegionSource::declared:
      return "declared";
    case RegionSource::rule:
      return "rule";
    case RegionSource::curvature:
      return "curvature";
  }
  return "?";
}

std::optional<RegionKind> region_kind_from_name(std::string_view name) {
  for (RegionKind k : kRegionKinds) {
    if (name == region_kind_name(k)) return k;
  }
  return std::nullopt;
}

namespace {

double arc_sign(const TrackPiece& p) { return p.turn_rad >= 0.0 ? 1.0 : -1.0; }

// Pose at distance d (0..length) into a piece.
Pose2 piece_pose_at(const TrackPiece& p, double d) {
  switch (p.kind) {
    case PieceKind::straight:
      return {p.start.position + d * p.start_dir, p.start.heading_rad};
    case PieceKind::vertex:
      return {p.start.position, p.start.heading_rad + p.turn_rad};
    case PieceKind::arc: {
      double sg = arc_sign(p);
      double h = p.start.heading_rad + sg * d / p.radius_mm;
      return {p.centre - (sg * p.radius_mm) * left_normal(h), h};
    }
  }
  return p.start;
}

// Closest point on one piece with the in-piece distance limited to [d_lo, d_hi].
struct Candidate {
  double d = 0.0;  // distance into the piece
  Pose2 pose;      // closest point and heading
  Vec2 tangent;    // unit tangent there (a vertex: the incoming leg's)
  bool clamped_lo = false;
  bool clamped_hi = false;
};

Candidate clamp_candidate(const TrackPiece& p, double d, double d_lo, double d_hi) {
  Candidate c;
  c.clamped_lo = d < d_lo;
  c.clamped_hi = d > d_hi;
  c.d = std::clamp(d, d_lo, d_hi);
  c.pose = piece_pose_at(p, c.d);
  c.tangent = p.kind == PieceKind::arc ? unit_from_heading(c.pose.heading_rad) : p.start_dir;
  return c;
}

Candidate closest_on_piece(const TrackPiece& p, Vec2 q, double d_lo, double d_hi) {
  switch (p.kind) {
    case PieceKind::vertex: {
      Candidate c;
      // The incoming tangent: on the outside wedge it gives the same side as the outgoing.
      c.pose = {p.start.position, p.start.heading_rad};
      c.tangent = p.start_dir;
      return c;
    }
    case PieceKind::straight:
      return clamp_candidate(p, dot(q - p.start.position, p.start_dir), d_lo, d_hi);
    case PieceKind::arc: {
      Vec2 v = q - p.centre;
      double sg = arc_sign(p);
      // The radial direction from the centre at heading h is -sg * left_normal(h).
      double phi = std::atan2(v.y_mm, v.x_mm);
      double h = phi + sg * kPi / 2.0;
      double delta = std::fmod(sg * (h - p.start.heading_rad), 2.0 * kPi);
      if (delta < 0.0) delta += 2.0 * kPi;
      double d = delta * p.radius_mm;
      double len = p.s_end_mm - p.s_start_mm;
      const bool in_gap = d > len;
      if (in_gap) {
        // In the gap of the circle the arc does not cover: the nearer end is closest.
        double to_start = norm(q - piece_pose_at(p, 0.0).position);
        double to_end = norm(q - piece_pose_at(p, len).position);
        d = to_start <= to_end ? 0.0 : len;
      }
      if (d < d_lo || d > d_hi) {
        // Outside the window the nearer window end is the closest allowed point.
        double to_lo = norm(q - piece_pose_at(p, d_lo).position);
        double to_hi = norm(q - piece_pose_at(p, d_hi).position);
        Candidate c = clamp_candidate(p, to_lo <= to_hi ? d_lo : d_hi, d_lo, d_hi);
        c.clamped_lo = to_lo <= to_hi;
        c.clamped_hi = !c.clamped_lo;
        return c;
      }
      if (in_gap) return clamp_candidate(p, d, d_lo, d_hi);  // the nearer end
      const double r = norm(v);
      if (!(r > 0.0)) return clamp_candidate(p, d, d_lo, d_hi);  // at the centre: any point is as near
      // On the arc the closest point is where v points, at the radius: its position and
      // tangent from v's direction, without the sine and cosine of the heading.
      const Vec2 u = (1.0 / r) * v;
      Candidate c;
      c.d = d;
      c.pose = {p.centre + p.radius_mm * u, p.start.heading_rad + sg * d / p.radius_mm};
      c.tangent = sg * Vec2{-u.y_mm, u.x_mm};
      return c;
    }
  }
  return {};
}

TrackProjection project_in_window(const Track& track, Vec2 q, double s_lo, double s_hi) {
  TrackProjection best;
  best.distance_mm = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(track.pieces.size());
  // Pieces are in order of s: start at the first that can reach the window.
  const int first = static_cast<int>(std::lower_bound(track.pieces.begin(), track.pieces.end(), s_lo,
                                                      [](const TrackPiece& p, double s) { return p.s_end_mm < s; }) -
                                     track.pieces.begin());
  for (int i = first; i < n; ++i) {
    const TrackPiece& p = track.pieces[i];
    if (p.s_start_mm > s_hi) break;
    if (p.s_end_mm < s_lo) continue;
    // No point of this piece can beat the best so far (ties still go through: a vertex wins them).
    if (norm(q - p.bound_centre) - p.bound_radius_mm > best.distance_mm + 1e-9) continue;
    double len = p.s_end_mm - p.s_start_mm;
    double d_lo = std::max(0.0, s_lo - p.s_start_mm);
    double d_hi = std::min(len, s_hi - p.s_start_mm);
    Candidate c = closest_on_piece(p, q, d_lo, d_hi);
    Vec2 offset = q - c.pose.position;
    double side = cross(c.tangent, offset);
    // At a vertex neither leg's tangent alone decides the side of a point straight ahead
    // of the incoming leg; their sum (the bisector's normal) does.
    if (p.kind == PieceKind::vertex) side += cross(p.end_dir, offset);
    double dist = norm(offset);
    // A leg clamped at its end ties with the vertex there; the vertex knows the side.
    const bool wins =
        dist < best.distance_mm - 1e-12 || (p.kind == PieceKind::vertex && dist <= best.distance_mm + 1e-12);
    if (wins) {
      best.s_mm = p.s_start_mm + c.d;
      best.lateral_mm = side >= 0.0 ? dist : -dist;
      best.distance_mm = dist;
      best.piece = i;
      best.heading_rad = p.kind == PieceKind::vertex ? p.start.heading_rad + p.turn_rad : c.pose.heading_rad;
      // d_lo > 0 (d_hi < len): the window, not the piece, ends there.
      best.at_window_edge = (c.clamped_lo && d_lo > 0.0) || (c.clamped_hi && d_hi < len);
      const bool fan = p.kind == PieceKind::vertex || c.d <= 0.0 || c.d >= len;
      best.along_mm = fan ? std::numeric_limits<double>::quiet_NaN() : dot(c.tangent, offset);
    }
  }
  return best;
}

}  // namespace

Track build_track(const std::string& name, Pose2 start, const std::vector<PieceSpec>& specs) {
  Track t;
  t.name = name;
  t.start = start;
  Pose2 pose = start;
  double s = 0.0;
  for (const PieceSpec& spec : specs) {
    TrackPiece p;
    p.kind = spec.kind;
    p.start = pose;
    p.s_start_mm = s;
    p.turn_rad = spec.kind == PieceKind::straight ? 0.0 : spec.turn_rad;
    double len = spec.kind == PieceKind::vertex ? 0.0 : spec.length_mm;
    if (spec.kind == PieceKind::arc) p.radius_mm = len / std::abs(spec.turn_rad);
    p.start_dir = unit_from_heading(pose.heading_rad);
    p.end_dir = unit_from_heading(pose.heading_rad + p.turn_rad);
    p.centre = pose.position + (arc_sign(p) * p.radius_mm) * left_normal(pose.heading_rad);
    p.s_end_mm = s + len;
    // Around the piece's middle: the farthest points are its ends (an arc's distance from
    // its midpoint grows along it up to half a turn, and no arc spans more than a turn).
    p.bound_centre = piece_pose_at(p, len / 2.0).position;
    p.bound_radius_mm =
        spec.kind == PieceKind::arc ? 2.0 * p.radius_mm * std::sin(std::abs(p.turn_rad) / 4.0) : len / 2.0;
    pose = piece_pose_at(p, len);
    p.end_position = pose.position;
    s = p.s_end_mm;
    t.pieces.push_back(p);
  }
  t.length_mm = s;
  return t;
}

DistinctPoints distinct_points(std::span<const Vec2> given) {
  // Closer than a micrometre is one point repeated: below what any course is drawn or
  // measured to, and a segment that short has no heading to speak of.
  constexpr double kRepeatedPointMm = 1e-3;
  DistinctPoints d;
  for (std::size_t k = 0; k < given.size(); ++k) {
    if (d.points.empty() || norm(given[k] - d.points.back()) > kRepeatedPointMm) {
      d.points.push_back(given[k]);
    } else {
      d.repeated.push_back(k);
    }
  }
  return d;
}

std::string repeated_points_note(const std::vector<std::size_t>& repeated) {
  if (repeated.size() == 1) return format("point %zu repeats the one before it (dropped)", repeated[0] + 1);
  std::string list;
  for (std::size_t k = 0; k < repeated.size() && k < 10; ++k) list += (k ? ", " : "") + std::to_string(repeated[k] + 1);
  if (repeated.size() > 10) list += ", ...";
  return format("%zu points repeat the one before them (dropped): ", repeated.size()) + list;
}

PolylinePieces polyline_pieces(std::span<const Vec2> points, double heading_rad) {
  PolylinePieces out;
  double heading = heading_rad;
  for (std::size_t k = 1; k < points.size(); ++k) {
    const Vec2 d = points[k] - points[k - 1];
    const double h = std::atan2(d.y_mm, d.x_mm);
    const double turn = wrap_angle_rad(h - heading);
    if (std::abs(turn) >= kPi - 1e-9) {
      out.turns_back_at = k - 1;
      return out;
    }
    if (std::abs(turn) > 1e-9) out.pieces.push_back({PieceKind::vertex, 0.0, turn});
    out.pieces.push_back({PieceKind::straight, norm(d), 0.0});
    heading = h;
  }
  return out;
}

std::optional<std::string> loop_closure_fault(const Track& t) {
  const Pose2 end = track_pose_at(t, t.length_mm);
  const double gap = norm(end.position - t.start.position);
  const double turn = std::abs(rad_to_deg(wrap_angle_rad(end.heading_rad - t.start.heading_rad)));
  if (gap <= 1.0 && turn <= 0.1) return std::nullopt;
  return format(
      "the layout ends %.1f mm from its start and %.2f degrees off its heading (a loop must close within "
      "1 mm and 0.1 degrees)",
      gap, turn);
}

Pose2 track_pose_at(const Track& track, double s_mm) {
  if (track.pieces.empty()) return track.start;
  s_mm = std::clamp(s_mm, 0.0, track.length_mm);
  // Last piece whose start is <= s: at a vertex that is the vertex, whose pose turns.
  auto it = std::upper_bound(track.pieces.begin(), track.pieces.end(), s_mm,
                             [](double s, const TrackPiece& p) { return s < p.s_start_mm; });
  const TrackPiece& p = *std::prev(it);
  if (p.kind == PieceKind::vertex || s_mm >= p.s_end_mm) {
    // s sits on the piece's end: use its end pose (after any turn).
    return piece_pose_at(p, p.s_end_mm - p.s_start_mm);
  }
  return piece_pose_at(p, s_mm - p.s_start_mm);
}

namespace {

// On an open track, a closest point at an end with the point ahead of that end (along
// the end's tangent) lies beyond the line, not beside it. A point on the end's normal (to
// a rounding: 1 nm) is beside it: the line's ends belong to the line, and a log moved
// rigidly with its track does not change which of its samples are.
void mark_beyond_end(const Track& track, Vec2 p, TrackProjection& r) {
  if (track.closed || track.pieces.empty()) return;
  constexpr double kOnTheNormalMm = 1e-6;
  if (r.s_mm <= 0.0) {
    const double along = dot(p - track.start.position, track.pieces.front().start_dir);
    if (along < -kOnTheNormalMm) r.beyond_end_mm = along;
  } else if (r.s_mm >= track.length_mm) {
    const TrackPiece& last = track.pieces.back();
    const double along = dot(p - piece_pose_at(last, last.s_end_mm - last.s_start_mm).position, last.end_dir);
    if (along > kOnTheNormalMm) r.beyond_end_mm = along;
  }
}

}  // namespace

TrackProjection project_to_track(const Track& track, Vec2 p) {
  TrackProjection r = project_in_window(track, p, 0.0, track.length_mm);
  r.at_window_edge = false;
  mark_beyond_end(track, p, r);
  return r;
}

TrackProjection project_to_track_near(const Track& track, Vec2 p, double s_lo_mm, double s_hi_mm) {
  if (track.closed && track.length_mm > 0.0) {
    // Lap by lap over the window, each part projected within one lap.
    if (s_hi_mm < s_lo_mm) s_hi_mm = s_lo_mm;
    const double L = track.length_mm;
    TrackProjection best;
    best.distance_mm = std::numeric_limits<double>::infinity();
    for (double lap = std::floor(s_lo_mm / L); lap * L <= s_hi_mm; lap += 1.0) {
      const double lo = std::max(s_lo_mm, lap * L) - lap * L, hi = std::min(s_hi_mm, (lap + 1) * L) - lap * L;
      if (hi < lo) continue;
      // At the start line the window goes on into the next lap: not a window edge there
      // (project_in_window flags only windows that start or end inside a piece).
      TrackProjection r = project_in_window(track, p, lo, hi);
      r.s_mm += lap * L;
      if (r.distance_mm < best.distance_mm) best = r;
    }
    return best;
  }
  s_lo_mm = std::max(0.0, s_lo_mm);
  s_hi_mm = std::min(track.length_mm, s_hi_mm);
  if (s_hi_mm < s_lo_mm) s_hi_mm = s_lo_mm;
  TrackProjection r = project_in_window(track, p, s_lo_mm, s_hi_mm);
  if (!r.at_window_edge) mark_beyond_end(track, p, r);
  return r;
}

TrackProjection project_widening(const Track& track, Vec2 p, double s_mm, double reach_mm) {
  if (!std::isfinite(s_mm) || !(reach_mm > 0.0)) return project_to_track(track, p);
  const double L = track.length_mm;
  const auto whole_lap = [&] { return track.closed && 2.0 * reach_mm >= L; };
  // The first window was tried and cut, unless on a loop it would have been a lap or more.
  int widenings = whole_lap() ? 0 : 1;
  if (widenings == 1) reach_mm *= 2.0;
  TrackProjection r;
  for (;; ++widenings, reach_mm *= 2.0) {
    if (whole_lap()) {
      // One lap centred on s: its two ends are one point of the loop, so nothing lies
      // beyond them (and a wider window would hold each point once a lap).
      r = project_to_track_near(track, p, s_mm - L / 2.0, s_mm + L / 2.0);
      r.at_window_edge = false;
      break;
    }
    if (!track.closed && s_mm - reach_mm <= 0.0 && s_mm + reach_mm >= L) {
      r = project_to_track(track, p);
      break;
    }
    r = project_to_track_near(track, p, s_mm - reach_mm, s_mm + reach_mm);
    if (!r.at_window_edge) break;
  }
  r.widenings = widenings;
  return r;
}

double track_s_in_lap(const Track& track, double s_mm) {
  if (!track.closed || track.length_mm <= 0.0) return std::clamp(s_mm, 0.0, track.length_mm);
  const double r = std::fmod(s_mm, track.length_mm);
  return r < 0.0 ? r + track.length_mm : r;
}

double distance_to_centreline_mm(const Track& track, Vec2 p) { return project_to_track(track, p).distance_mm; }

namespace {

// How far q lies from a piece (mm): closest_on_piece's distance without finding where along
// the piece, so that an arc needs no angle (no atan2, no sin/cos): q's direction from the
// centre is inside the arc's wedge by the signs of two cross products.
double distance_to_piece_mm(const TrackPiece& p, Vec2 q) {
  if (p.kind != PieceKind::arc) return norm(q - closest_on_piece(p, q, 0.0, p.s_end_mm - p.s_start_mm).pose.position);
  const Vec2 v = q - p.centre;
  const double sg = arc_sign(p);
  // The radial directions at the arc's ends (from the centre), in the order it turns.
  const Vec2 r0 = p.start.position - p.centre, r1 = p.end_position - p.centre;
  const bool past_start = sg * cross(r0, v) >= 0.0, before_end = sg * cross(v, r1) >= 0.0;
  const bool inside = std::abs(p.turn_rad) <= kPi ? past_start && before_end : past_start || before_end;
  if (inside) return std::abs(norm(v) - p.radius_mm);
  // In the gap of the circle the arc does not cover: the nearer end.
  return std::min(norm(q - p.start.position), norm(q - p.end_position));
}

}  // namespace

double distance_to_centreline_mm(const Track& track, Vec2 p, int& hint) {
  const int n = static_cast<int>(track.pieces.size());
  if (n == 0) return distance_to_centreline_mm(track, p);
  const auto piece_distance = [&](int i) { return distance_to_piece_mm(track.pieces[static_cast<std::size_t>(i)], p); };
  if (hint < 0 || hint >= n) hint = 0;
  double best = piece_distance(hint);
  int nearest = hint;
  for (int i = 0; i < n; ++i) {
    const TrackPiece& piece = track.pieces[static_cast<std::size_t>(i)];
    // No point of the piece is nearer than its bound allows (squared: no root per piece).
    const Vec2 to_bound = p - piece.bound_centre;
    const double reach = best + piece.bound_radius_mm;
    if (i == hint || dot(to_bound, to_bound) > reach * reach) continue;
    const double d = piece_distance(i);
    if (d < best) best = d, nearest = i;
  }
  hint = nearest;
  return best;
}

std::vector<Vec2> track_polyline(const Track& track, double max_step_mm) {
  std::vector<Vec2> pts;
  pts.push_back(track.start.position);
  for (const TrackPiece& p : track.pieces) {
    double len = p.s_end_mm - p.s_start_mm;
    if (len <= 0.0) continue;
    int n = std::max(1, static_cast<int>(std::ceil(len / max_step_mm)));
    for (int k = 1; k <= n; ++k) pts.push_back(piece_pose_at(p, len * k / n).position);
  }
  return pts;
}

double illuminance_lux(const Track& track, Vec2 p) {
  double lux = track.ambient_lux;
  for (const LightZone& z : track.light_zones) {
    double r = norm(p - z.centre);
    double f = 0.0;
    if (z.edge_mm <= 0.0) {
      f = r <= z.radius_mm ? 1.0 : 0.0;
    } else {
      // Smoothstep across the edge band [radius - edge/2, radius + edge/2].
      double u = std::clamp((z.radius_mm + z.edge_mm / 2.0 - r) / z.edge_mm, 0.0, 1.0);
      f = u * u * (3.0 - 2.0 * u);
    }
    lux = std::max(lux, track.ambient_lux + f * (z.lux - track.ambient_lux));
  }
  return lux;
}

}  // namespace magnav
