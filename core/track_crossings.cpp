#include "core/track_crossings.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace magnav {

std::vector<TrackCrossing> find_track_crossings(const Track& t) {
  std::vector<TrackCrossing> out;
  if (!(t.length_mm > 0.0)) return out;
  // Steps of 5 mm (at most half a million of them: a track kilometres long, coarser).
  const std::size_t n = static_cast<std::size_t>(std::ceil(std::min(t.length_mm / 5.0, 5e5)));
  const double step = t.length_mm / static_cast<double>(n);
  std::vector<Vec2> p(n + 1);
  std::vector<double> s(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    s[k] = t.length_mm * static_cast<double>(k) / static_cast<double>(n);
    p[k] = track_pose_at(t, s[k]).position;
    // (Beyond a million kilometres from the origin no grid of millimetre cells is counted.)
    if (!(std::abs(p[k].x_mm) < 1e15 && std::abs(p[k].y_mm) < 1e15)) return out;
  }
  // Segments into a grid of cells four steps wide (a segment touches at most four), so
  // that only segments sharing a cell are compared.
  const double cell = 4.0 * step;
  std::map<std::pair<long, long>, std::vector<std::size_t>> cells;
  const auto cell_of = [cell](double v) { return static_cast<long>(std::floor(v / cell)); };
  for (std::size_t k = 0; k < n; ++k) {
    const long x0 = cell_of(std::min(p[k].x_mm, p[k + 1].x_mm)), x1 = cell_of(std::max(p[k].x_mm, p[k + 1].x_mm));
    const long y0 = cell_of(std::min(p[k].y_mm, p[k + 1].y_mm)), y1 = cell_of(std::max(p[k].y_mm, p[k + 1].y_mm));
    for (long x = x0; x <= x1; ++x)
      for (long y = y0; y <= y1; ++y) cells[{x, y}].push_back(k);
  }
  // Legs this close in arc length are one leg (on a loop, across the start line too).
  const auto apart = [&](double a, double b) {
    double d = std::abs(a - b);
    if (t.closed) d = std::min(d, t.length_mm - d);
    return d > 10.0;
  };
  for (const auto& [key, segs] : cells) {
    for (std::size_t i = 0; i < segs.size(); ++i) {
      for (std::size_t j = i + 1; j < segs.size(); ++j) {
        const std::size_t a = std::min(segs[i], segs[j]), b = std::max(segs[i], segs[j]);
        const Vec2 da = p[a + 1] - p[a], db = p[b + 1] - p[b];
        const double denom = cross(da, db);
        if (std::abs(denom) < 1e-12) continue;  // parallel
        const double u = cross(p[b] - p[a], db) / denom, v = cross(p[b] - p[a], da) / denom;
        // (A rounding's slack at the ends: the line may cross at its very start. A crossing
        // on a shared end is found twice and kept once, below.)
        constexpr double kSlack = 1e-9;
        if (u < -kSlack || u > 1.0 + kSlack || v < -kSlack || v > 1.0 + kSlack) continue;
        const double sa = std::clamp(s[a] + u * (s[a + 1] - s[a]), 0.0, t.length_mm);
        const double sb = std::clamp(s[b] + v * (s[b + 1] - s[b]), 0.0, t.length_mm);
        if (!apart(sa, sb)) continue;
        // The same crossing found through another pair of segments (the point on a cell edge).
        const bool known = std::any_of(out.begin(), out.end(), [&](const TrackCrossing& c) {
          return !apart(c.s_first_mm, sa) && !apart(c.s_second_mm, sb);
        });
        if (!known) out.push_back({p[a] + u * da, sa, sb});
      }
    }
  }
  std::sort(out.begin(), out.end(),
            [](const TrackCrossing& x, const TrackCrossing& y) { return x.s_first_mm < y.s_first_mm; });
  return out;
}

}  // namespace magnav
