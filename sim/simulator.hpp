// One simulated run: the firmware library driven through a simulated HAL on the
// scheduler's timeline, the plant integrated between the timeline's events
// (robot_physics), the sensors sampled when the tasks sample them (line_sensors,
// ground_truth), every balance tick recorded (telemetry_recorder), and the run stopped by
// the analysis's own end rules (end_monitor).
//
// A run: the Hall calibration pass (if the robot has one), then the robot is held upright
// while the firmware calibrates its gyro and arms, then released (t = 0 of the telemetry)
// and run until it completes the track, loses the line, falls, or hits the time limit.
#pragma once

#include "sim/run_result.hpp"
#include "sim/scenario.hpp"

namespace magnav::sim {

class HalRecording;
// `recording`, when given, hears every HAL read and task tick (for a replay on a target).
RunResult run_scenario(const Scenario& scenario, HalRecording* recording = nullptr);

}  // namespace magnav::sim
