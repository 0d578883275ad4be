// What one simulated run produces: the telemetry (one row per balance tick after release),
// the task timeline, and how and why it ended.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/telemetry.hpp"
#include "sim/scheduler.hpp"

namespace magnav::sim {

// Why the simulator stopped. completed, track_lost and fell are the analysis's verdicts
// reached while running; the others are the simulator's own.
enum class EndReason { completed, track_lost, fell, time_limit, never_armed, firmware_rejected };

// "completed", "track_lost", "fell", "time_limit", "never_armed", "firmware_rejected".
const char* end_reason_name(EndReason r);
std::optional<EndReason> end_reason_from_name(std::string_view name);

struct RunResult {
  TelemetryTable telemetry;
  // The firmware's steering kp ((mm/s)/mm) at each telemetry row: what a gain schedule did
  // (not a telemetry column: the logged contract is the robot's).
  std::vector<float> steering_kp;
  Trace trace;
  EndReason end_reason = EndReason::time_limit;
  std::string end_detail;   // firmware_rejected: the firmware's reason
  double duration_s = 0.0;  // simulated time after release
  double release_time_s = 0.0;
  int64_t full_steps_lost[2] = {0, 0};
  bool hall_calibrated = false;
  double max_balance_period_jitter_us = 0.0;
  // A route through junctions: how many of the firmware's route entries it acted on, and
  // the tag reader's passes over tags and the reads it missed.
  int route_entries_done = 0;
  int tag_passes = 0, tag_reads_missed = 0;
};

}  // namespace magnav::sim
