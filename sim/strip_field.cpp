#include "sim/strip_field.hpp"

#include <algorithm>
#include <cmath>

namespace magnav::sim {

namespace {

double min_height(double h) { return std::max(h, 0.05); }  // touching: the limit, not a singularity

// Sum of corner terms of one charged sheet x in [x1, inf), y in [-a, a], at height d.
double sheet_semi_infinite(double x, double y, double x1, double a, double d) {
  double sum = 0.0;
  for (int j = 0; j < 2; ++j) {
    const double yj = j == 0 ? -a : a, sj = j == 0 ? -1.0 : 1.0;
    const double X = x1 - x, Y = yj - y;
    const double far = std::atan(Y / d);  // the corner at x = +infinity
    const double near = std::atan(X * Y / (d * std::sqrt(X * X + Y * Y + d * d)));
    sum += sj * (far - near);
  }
  return sum;
}

}  // namespace

double strip_bz_gauss(const StripParams& p, double u, double h) {
  const double a = p.width_mm / 2.0;
  h = min_height(h);
  // F(z) = atan((u+a)/z) - atan((u-a)/z) is the angle between the vectors (z, u+a) and
  // (z, u-a), which is the angle of w(z) = (z^2 + u^2 - a^2, 2 a z), in (0, pi) for z > 0;
  // F(h) - F(h + t) is then the angle from w(h + t) to w(h): one atan2 instead of four.
  const auto w = [&](double z) { return Vec2{z * z + u * u - a * a, 2.0 * a * z}; };
  const Vec2 top = w(h), bottom = w(h + p.thickness_mm);
  return p.remanence_t / (2.0 * kPi) * std::atan2(cross(bottom, top), dot(bottom, top)) * 1e4;
}

double semi_infinite_strip_bz_gauss(const StripParams& p, double along, double lateral, double h) {
  const double a = p.width_mm / 2.0;
  h = min_height(h);
  const double top = sheet_semi_infinite(along, lateral, 0.0, a, h);
  const double bottom = sheet_semi_infinite(along, lateral, 0.0, a, h + p.thickness_mm);
  return p.remanence_t / (4.0 * kPi) * (top - bottom) * 1e4;
}

double distance_to_rounded_corner_mm(Vec2 p, Vec2 vertex, Vec2 t_in, Vec2 t_out, double radius_mm) {
  const double turn = std::atan2(cross(t_in, t_out), dot(t_in, t_out));  // + left
  const double leg_in = std::fabs(cross(t_in, p - vertex)), leg_out = std::fabs(cross(t_out, p - vertex));
  if (std::fabs(turn) < 1e-12) return leg_in;
  const double tangent = radius_mm * std::tan(std::fabs(turn) / 2.0);  // vertex to each tangent point
  const Vec2 p1 = vertex - tangent * t_in, p2 = vertex + tangent * t_out;
  const Vec2 n_in{-t_in.y_mm, t_in.x_mm};  // left of the incoming leg
  const Vec2 centre = p1 + (turn > 0 ? radius_mm : -radius_mm) * n_in;
  const bool past_p1 = dot(p - p1, t_in) > 0.0, before_p2 = dot(p - p2, t_out) < 0.0;
  if (past_p1 && before_p2) return std::fabs(std::sqrt(dot(p - centre, p - centre)) - radius_mm);
  if (!past_p1 && before_p2) return leg_in;
  if (past_p1 && !before_p2) return leg_out;
  return std::min(leg_in, leg_out);
}

namespace {

// One line's strip (the main line or a branch's path).
double line_strip_bz_gauss(const StripParams& p, const Track& track, Vec2 q, double h, int* hint) {
  // Beyond a few widths and gaps a leg's field is negligible: corners matter only nearby.
  const double reach = 3.0 * (p.width_mm + h + p.thickness_mm) + p.corner_radius_mm + p.joint_gap_mm;
  const int n = static_cast<int>(track.pieces.size());
  for (int i = 1; i + 1 < n; ++i) {
    const TrackPiece& v = track.pieces[i];
    if (v.kind != PieceKind::vertex) continue;
    const Vec2 to_vertex = q - v.start.position;
    if (dot(to_vertex, to_vertex) > reach * reach) continue;
    const TrackPiece& in = track.pieces[i - 1];
    const TrackPiece& out = track.pieces[i + 1];
    if (in.kind != PieceKind::straight || out.kind != PieceKind::straight) break;
    if (p.corner_radius_mm > 0.0) {
      const double u =
          distance_to_rounded_corner_mm(q, v.start.position, in.start_dir, out.start_dir, p.corner_radius_mm);
      return strip_bz_gauss(p, u, h);
    }
    const Vec2 d = q - v.start.position;
    // Incoming leg, seen from the vertex looking back along it; it reaches w/2 past V.
    const Vec2 t_in = -1.0 * in.start_dir;
    const double b_in = semi_infinite_strip_bz_gauss(p, dot(d, t_in) + p.width_mm / 2.0, cross(t_in, d), h);
    // Outgoing leg, starting w/2 after V.
    const Vec2 t_out = out.start_dir;
    const double b_out =
        semi_infinite_strip_bz_gauss(p, dot(d, t_out) - p.width_mm / 2.0 - p.joint_gap_mm, cross(t_out, d), h);
    return b_in + b_out;
  }
  return strip_bz_gauss(p, hint ? distance_to_centreline_mm(track, q, *hint) : distance_to_centreline_mm(track, q), h);
}

}  // namespace

double track_strip_bz_gauss(const StripParams& p, const Track& track, Vec2 q, double h, int* main_hint) {
  double bz = line_strip_bz_gauss(p, track, q, h, main_hint);
  // Strips superpose: at a fork the branch's strip leaves from under the main line's.
  // A strip farther than a few widths adds nothing measurable (and is skipped).
  const double reach = 3.0 * (p.width_mm + h + p.thickness_mm);
  for (const TrackBranch& b : track.branches)
    if (distance_to_centreline_mm(b.path, q) < reach) bz += line_strip_bz_gauss(p, b.path, q, h, nullptr);
  return bz;
}

}  // namespace magnav::sim
