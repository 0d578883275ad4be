// A robot's log as the renderer replays it: the pose from the log (the axle's, or the
// sensor's set back by the look-ahead), the heading from the log or from the path, the
// pitch from the log (upright without one), the wheels turned by the step rates, the
// odometry or, failing both, the distance driven.
#pragma once

#include <string>

#include "analysis/align.hpp"
#include "core/telemetry.hpp"
#include "core/track.hpp"
#include "render/playback.hpp"

namespace magnav::views {

struct LogLook {
  double steps_per_rev = 3200;  // microsteps per wheel revolution, for v_left_sps / v_right_sps
  render::RobotLook look;       // lookahead_mm is measured from the log when it has both poses
};

// Throws InputError naming `source` when the log has no pose to replay.
render::RunPlayback playback_of_log(const TelemetryTable& log, const AlignedRun& aligned, const Track& track,
                                    const std::string& name, LogLook look, const std::string& source);

}  // namespace magnav::views
