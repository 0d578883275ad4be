// What really happened at one balance tick, captured with its IMU sample for the tick's
// telemetry row: where the axle and the leading sensor are, the true pitch, and the true
// lateral error of the sensor from the centreline, found by following the sensor along
// the track (its arc length only moves forward).
#pragma once

#include "core/geometry.hpp"
#include "core/track.hpp"
#include "sim/robot_physics.hpp"

namespace magnav::sim {

struct Truth {
  Vec2 axle, sensor;
  double heading = 0, pitch_deg = 0, e_true_mm = 0, s_mm = 0, lux = 0;
};

class GroundTruth {
 public:
  // The sensor `lookahead_mm` ahead of the axle, followed along `track` from start_s_mm.
  GroundTruth(const Track& track, double lookahead_mm, double start_s_mm)
      : track_(track), lookahead_mm_(lookahead_mm), track_s_mm_(start_s_mm), progress_s_mm_(start_s_mm) {}
  const Truth& capture(const RobotPhysics& physics);
  const Truth& last() const { return truth_; }
  // The farthest the leading sensor has got along the track, mm (a robot backing up keeps it).
  double progress_mm() const { return progress_s_mm_; }

 private:
  const Track& track_;
  const double lookahead_mm_;
  double track_s_mm_;     // where the sensor is along the track now
  double progress_s_mm_;  // the farthest it has been
  Truth truth_;
};

}  // namespace magnav::sim
