// Alignment: each telemetry sample gets an arc length s on the track and a lateral error.
//
// With a pose (sx_mm/sy_mm of the leading sensor, else x_mm/y_mm) the sample is projected
// onto the track by a progress-aware projection: s only moves forward, within a window
// sized from the time step, and a sample too far from the line or heading against it is
// not aligned. Without a pose (a real robot's serial log) s comes from s_odom_mm.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/telemetry.hpp"
#include "core/track.hpp"

namespace magnav {

enum class ErrorChannel { automatic, truth, estimated };

struct AlignOptions {
  ErrorChannel channel = ErrorChannel::automatic;  // automatic: true where present
  double gate_distance_mm = 200.0;   // farther from the line than this: not aligned
  double gate_heading_deg = 100.0;   // heading off the tangent by more: not aligned
  double window_back_mm = 2.0;       // how far s may step back (noise at rest)
  double window_ahead_mm = 50.0;     // plus max_speed * dt
  double max_speed_mm_s = 2000.0;
  double sensor_lead_mm = 0.0;       // added to s_odom_mm when there is no pose
};

// One aligned run: arrays indexed by aligned sample, in time order.
struct AlignedRun {
  std::vector<double> t_s;
  std::vector<double> s_mm;
  std::vector<double> e_mm;        // the chosen channel
  std::vector<double> e_other_mm;  // the other channel, when the log has both
  std::vector<double> e_true_mm;   // ground truth when known (for loss detection)
  std::vector<double> pitch_deg;   // empty when the log has no pitch
  std::vector<unsigned char> lost_flag;  // the robot's own line_lost flag, when logged
  std::size_t total_samples = 0;
  std::string channel;        // "true" | "estimated"
  std::string other_channel;  // "" when only one channel exists
  std::string pitch_source;   // column used for pitch, "" when none
  std::string s_source;       // "pose" | "s_odom_mm"
};

// Throws InputError naming `source` when the log cannot be aligned: no usable error
// channel, time not in seconds, too few samples on the track, or a track that plainly
// is not the one the log was recorded on.
AlignedRun align_telemetry(const TelemetryTable& log, const Track& track, const AlignOptions& options,
                           const std::string& source);

}  // namespace magnav
