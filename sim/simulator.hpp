// One simulated run: the plant integrated with fixed-step RK4 (split exactly at firmware
// events), the sensor models sampled when the tasks sample them, and the firmware library
// driven through a simulated HAL on the scheduler's timeline.
//
// A run: the Hall calibration pass (if the robot has one), then the robot is held upright
// while the firmware calibrates its gyro and arms, then released (t = 0 of the telemetry)
// and run until it completes the track, loses the line, falls, or hits the time limit.
#pragma once

#include <cstdint>
#include <string>

#include "core/telemetry.hpp"
#include "sim/scenario.hpp"
#include "sim/scheduler.hpp"

namespace magnav::sim {

struct RunResult {
  TelemetryTable telemetry;   // one row per balance tick after release
  Trace trace;
  std::string end_reason;     // completed | track_lost | fell | time_limit | never_armed
  double duration_s = 0.0;    // simulated time after release
  double release_time_s = 0.0;
  int64_t full_steps_lost[2] = {0, 0};
  bool hall_calibrated = false;
  double max_balance_period_jitter_us = 0.0;
};

RunResult run_scenario(const Scenario& scenario);

}  // namespace magnav::sim
