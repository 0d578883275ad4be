#include "sim/ground_truth.hpp"

#include <algorithm>
#include <cmath>

namespace magnav::sim {

const Truth& GroundTruth::capture(const RobotPhysics& physics) {
  const Vec2 sensor = physics.mounted(lookahead_mm_, 0.0).floor;
  // A window around the last position: near a corner or a crossing the sensor cannot snap
  // onto a distant piece of the line. It follows the sensor both ways, widened where the
  // closest point lies beyond it (a robot that backs up, parked at a route's end or at a
  // balancing start, is measured where it is, never at the window's edge).
  const TrackProjection pr = project_following(track_, sensor, track_s_mm_, 50.0);
  track_s_mm_ = pr.s_mm;
  progress_s_mm_ = std::max(progress_s_mm_, pr.s_mm);
  truth_.axle = physics.axle_mm();
  truth_.sensor = sensor;
  truth_.heading = physics.plant().psi_rad;
  truth_.pitch_deg = physics.plant().theta_rad * kRadToDeg;
  // Past the end of an open line the sensor is off it, not beside it: no lateral error.
  truth_.e_true_mm = pr.beyond_end_mm > 0.0 ? NAN : pr.lateral_mm;
  truth_.s_mm = pr.s_mm;
  truth_.lux = illuminance_lux(track_, sensor);
  return truth_;
}

}  // namespace magnav::sim
