// When a simulated run is over: the robot fell (the analysis's fall rule on the true
// pitch, or the state blew up), the leading sensor reached the end of the track, the line
// has been lost (the analysis's loss rule, core/run_status.hpp) for after_loss_s, or the
// time limit; while still held, the firmware never armed.
#pragma once

#include <optional>

#include "core/run_status.hpp"
#include "sim/robot_physics.hpp"
#include "sim/run_result.hpp"
#include "sim/scenario.hpp"

namespace magnav::sim {

class EndMonitor {
 public:
  // `end`'s rules; a robot still held after hold_time_max_s never armed; the run is over
  // once the sensor has come track_length_mm along.
  EndMonitor(const EndParams& end, double hold_time_max_s, double track_length_mm)
      : end_(end), hold_time_max_s_(hold_time_max_s), track_length_mm_(track_length_mm), loss_(end.rule.lost_time_s) {}
  // Each telemetry row, at `now_s` after release: the loss rule on the robot's own flag and
  // the true error.
  void observe_row(double now_s, bool line_lost_flag, double e_true_mm);
  // Whether the run is over at now_s (the simulated clock, s; the physics may lag it by less
  // than a step); `progress_mm` is how far along the track the sensor is.
  std::optional<EndReason> check(const RobotPhysics& physics, double now_s, double release_s, double progress_mm) const;

 private:
  const EndParams end_;
  const double hold_time_max_s_, track_length_mm_;
  LineLossDetector loss_;
  std::size_t rows_ = 0;
  std::optional<double> lost_at_s_;           // when the loss had lasted lost_time_s
  mutable std::optional<double> ended_at_s_;  // when the sensor reached the track's end
};

}  // namespace magnav::sim
