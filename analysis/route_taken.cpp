#include "analysis/route_taken.hpp"

#include "core/error.hpp"
#include "core/track_route.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace magnav {

namespace {

// A point of a branch that only a robot on it passes over: the first that lies apart from
// the main line (soon after a fork, before a spur's end where a robot may stop short).
Vec2 telltale_point(const TrackBranch& b, const Track& main) {
  return track_pose_at(b.path, branch_apart(b, main).after_fork_mm).position;
}

}  // namespace

namespace {

// The sensor's path (sx_mm, sy_mm), else the axle's (x_mm, y_mm); null without either.
struct LoggedPath {
  const double *x = nullptr, *y = nullptr;
};
LoggedPath logged_path(const TelemetryView& log) {
  const bool sensor = log.column(TelemetryColumn::sx_mm) && log.column(TelemetryColumn::sy_mm);
  LoggedPath p{sensor ? log.column(TelemetryColumn::sx_mm) : log.column(TelemetryColumn::x_mm),
               sensor ? log.column(TelemetryColumn::sy_mm) : log.column(TelemetryColumn::y_mm)};
  if (!p.x || !p.y) p = {};
  return p;
}

}  // namespace

std::vector<std::string> branches_driven(const TelemetryView& log, const Track& layout) {
  const auto [x, y] = logged_path(log);
  if (!x) return {};
  std::vector<std::pair<std::size_t, std::string>> passed;  // (row, branch)
  for (const TrackBranch& b : layout.branches) {
    const Vec2 p = telltale_point(b, layout);
    for (std::size_t i = 0; i < log.rows(); ++i) {
      if (std::hypot(x[i] - p.x_mm, y[i] - p.y_mm) <= layout.line_width_mm) {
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

ScoringRoute scoring_route(const TelemetryView& log, const Track& layout, const RouteRequest& request,
                           const std::string& source) {
  ScoringRoute out;
  if (layout.branches.empty()) {
    if (request.planned || request.end_tag > 0) {
      throw InputError(source + ": `route` and `route_end_tag` are for tracks with junctions; track '" + layout.name +
                       "' has none");
    }
    out.track = layout;
    return out;
  }
  const bool has_pose = logged_path(log).x != nullptr;
  RunMetrics::Route& route = out.route.emplace();
  route.planned = request.planned;
  if (has_pose) {
    route.taken = branches_driven(log, layout);
  } else if (!request.planned) {
    throw InputError(source + ": track '" + layout.name +
                     "' has junctions and the log has no pose (x_mm, y_mm), so which branches it drove is unknown: "
                     "give `route` BRANCH,... (the branches taken, in order; `route` none for the main line)");
  }
  try {
    out.track = route_track(layout, route.taken ? *route.taken : *route.planned);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  if (request.end_tag > 0) {
    const auto tag = std::find_if(out.track.tags.begin(), out.track.tags.end(),
                                  [&](const TrackTag& t) { return t.id == request.end_tag; });
    if (tag == out.track.tags.end()) {
      throw InputError(source + ": `route_end_tag` " + std::to_string(request.end_tag) + ": the route (" +
                       out.track.name + ") passes no tag of that id");
    }
    const std::string name = out.track.name;
    out.track = track_up_to(out.track, tag->at_s_mm);
    out.track.name = name + " to tag " + std::to_string(request.end_tag);
  }
  return out;
}

}  // namespace magnav
