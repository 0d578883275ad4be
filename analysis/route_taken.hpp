// Which branches of a track with junctions a run drove, from its logged positions: a branch
// counts as driven when the path passed (within the line's width) over a point of it that
// lies three line widths from the main line, in the order the path got there.
#pragma once

#include <string>
#include <vector>

#include "analysis/metrics.hpp"
#include "core/telemetry.hpp"
#include "core/track.hpp"

namespace magnav {

// The sensor's path (sx_mm, sy_mm), else the axle's (x_mm, y_mm); empty without either.
std::vector<std::string> branches_driven(const TelemetryView& log, const Track& layout);

// What a log on a track with junctions is scored along.
struct RouteRequest {
  std::optional<std::vector<std::string>> planned;  // the branches the run was meant to take
  int end_tag = 0;                                  // > 0: the route ends at this tag (a stop)
};
struct ScoringRoute {
  Track track;                             // the route as a track (route_track), cut at the end tag; else the track
  std::optional<RunMetrics::Route> route;  // on a track with junctions: planned as requested, taken from the pose
};
// What a log is scored along. On a track without junctions, the track itself (a plan or an
// end tag asked of it is refused, not ignored). On one with junctions, a log with a pose
// along the branches it drove (a wrong turn is then no lateral error, and shows as taken !=
// planned); one without, along the planned route, which it must then be given. Throws
// InputError naming `source`: a route asked of a track without junctions, no pose and no
// plan, a plan or end tag the layout does not have.
ScoringRoute scoring_route(const TelemetryView& log, const Track& layout, const RouteRequest& request,
                           const std::string& source);

}  // namespace magnav
