// Which branches of a track with junctions a run drove, from its logged positions: a branch
// counts as driven when the path passed (within the line's width) over a point of it that
// lies three line widths from the main line, in the order the path got there.
#pragma once

#include <string>
#include <vector>

#include "core/telemetry.hpp"
#include "core/track.hpp"

namespace magnav {

// The sensor's path (sx_mm, sy_mm), else the axle's (x_mm, y_mm); empty without either.
std::vector<std::string> branches_driven(const TelemetryTable& log, const Track& layout);

}  // namespace magnav
