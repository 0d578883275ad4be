#include "sim/strip_field.hpp"

#include <algorithm>
#include <cmath>

namespace magnav::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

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

namespace {

// One line's strip (the main line or a branch's path).
double line_strip_bz_gauss(const StripParams& p, const Track& track, Vec2 q, double h, int* hint) {
  // Beyond a few widths and gaps a leg's field is negligible: corners matter only nearby.
  const double reach = 3.0 * (p.width_mm + h + p.thickness_mm);
  const int n = static_cast<int>(track.pieces.size());
  for (int i = 1; i + 1 < n; ++i) {
    const TrackPiece& v = track.pieces[i];
    if (v.kind != PieceKind::vertex) continue;
    const Vec2 to_vertex = q - v.start.position;
    if (dot(to_vertex, to_vertex) > reach * reach) continue;
    const TrackPiece& in = track.pieces[i - 1];
    const TrackPiece& out = track.pieces[i + 1];
    if (in.kind != PieceKind::straight || out.kind != PieceKind::straight) break;
    const Vec2 d = q - v.start.position;
    // Incoming leg, seen from the vertex looking back along it; it reaches w/2 past V.
    const Vec2 t_in = -1.0 * in.start_dir;
    const double b_in = semi_infinite_strip_bz_gauss(p, dot(d, t_in) + p.width_mm / 2.0,
                                                     cross(t_in, d), h);
    // Outgoing leg, starting w/2 after V.
    const Vec2 t_out = out.start_dir;
    const double b_out = semi_infinite_strip_bz_gauss(p, dot(d, t_out) - p.width_mm / 2.0,
                                                      cross(t_out, d), h);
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
