#include "analysis/route_taken.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace magnav {

namespace {

// A point of a branch that only a robot on it passes over: the first that lies three line
// widths from the main line (soon after a fork, before a spur's end where a robot may stop
// short), else the farthest.
Vec2 telltale_point(const TrackBranch& b, const Track& main) {
  Vec2 best = track_pose_at(b.path, b.path.length_mm / 2).position;
  double far = -1.0;
  for (const Vec2& p : track_polyline(b.path, 5.0)) {
    const double d = distance_to_centreline_mm(main, p);
    if (d >= 3.0 * main.line_width_mm) return p;
    if (d > far) far = d, best = p;
  }
  return best;
}

}  // namespace

std::vector<std::string> branches_driven(const TelemetryTable& log, const Track& layout) {
  const bool sensor = log.column(TelemetryColumn::sx_mm) && log.column(TelemetryColumn::sy_mm);
  const auto* x = sensor ? log.column(TelemetryColumn::sx_mm) : log.column(TelemetryColumn::x_mm);
  const auto* y = sensor ? log.column(TelemetryColumn::sy_mm) : log.column(TelemetryColumn::y_mm);
  if (!x || !y) return {};
  std::vector<std::pair<std::size_t, std::string>> passed;  // (row, branch)
  for (const TrackBranch& b : layout.branches) {
    const Vec2 p = telltale_point(b, layout);
    for (std::size_t i = 0; i < x->size(); ++i) {
      if (std::hypot((*x)[i] - p.x_mm, (*y)[i] - p.y_mm) <= layout.line_width_mm) {
        passed.emplace_back(i, b.name);
        break;
      }
    }
  }
  std::sort(passed.begin(), passed.end());
  std::vector<std::string> out;
  for (auto& [row, name] : passed) out.push_back(name);
  return out;
}

}  // namespace magnav
