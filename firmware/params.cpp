#include "firmware/params.hpp"

#include <cmath>

#include "firmware/text.hpp"

namespace magnav::fw {

namespace {

using P = FirmwareParams;

constexpr int32_t one(const P&) { return 1; }
constexpr int32_t hall_len(const P& p) { return p.hall.channels; }
constexpr int32_t ir_len(const P&) { return kIrChannels; }
constexpr int32_t route_len(const P& p) { return p.route.entries; }

#define REAL(path, unit, lo, hi, field)                                                       \
  ParamSpec {                                                                                 \
    path, unit, ParamType::real, lo, hi, nullptr, [](P& p) { return &p.field; }, nullptr, one \
  }
#define INT(path, unit, lo, hi, field)                                                           \
  ParamSpec {                                                                                    \
    path, unit, ParamType::integer, lo, hi, nullptr, nullptr, [](P& p) { return &p.field; }, one \
  }
#define CHOICE(path, names, field)                                                        \
  ParamSpec {                                                                             \
    path, "", ParamType::choice, 0, 0, names, nullptr, [](P& p) { return &p.field; }, one \
  }
#define ARRAY(path, unit, lo, hi, field, len)                                                          \
  ParamSpec {                                                                                          \
    path, unit, ParamType::real_array, lo, hi, nullptr, [](P& p) { return &p.field[0]; }, nullptr, len \
  }

// The declared table: JSON path, unit, valid range. Ranges are physical plausibility for
// a hobby-scale robot, wide enough for studies, narrow enough to catch unit mistakes.
const ParamSpec kTable[] = {
    CHOICE("modality", "hall|ir", modality),
    REAL("geometry.wheel_radius_mm", "mm", 5, 200, geometry.wheel_radius_mm),
    REAL("geometry.track_width_mm", "mm", 20, 1000, geometry.track_width_mm),
    INT("motor.full_steps_per_rev", "steps/rev", 24, 400, motor.full_steps_per_rev),
    INT("motor.microsteps", "1/step", 1, 16, motor.microsteps),
    REAL("motor.max_step_rate_sps", "steps/s", 100, 100000, motor.max_step_rate_sps),
    REAL("motor.forward_sign", "+1|-1", -1, 1, motor.forward_sign),
    REAL("imu.accel_lsb_per_g", "LSB/g", 2048, 16384, imu.accel_lsb_per_g),
    REAL("imu.gyro_lsb_per_dps", "LSB/(deg/s)", 16.4f, 131, imu.gyro_lsb_per_dps),
    REAL("imu.axis_sign", "+1|-1", -1, 1, imu.axis_sign),
    INT("imu.fail_ticks", "ticks", 1, 1000, imu.fail_ticks),
    REAL("estimation.filter_tau_s", "s", 0.01f, 20, estimation.filter_tau_s),
    REAL("estimation.disarmed_tau_s", "s", 0.001f, 20, estimation.disarmed_tau_s),
    REAL("estimation.accel_compensation", "fraction", 0, 1.5f, estimation.accel_compensation),
    INT("estimation.calib_samples", "samples", 10, 10000, estimation.calib_samples),
    REAL("estimation.calib_still_gyro_dps", "deg/s", 0.01f, 50, estimation.calib_still_gyro_dps),
    REAL("estimation.calib_still_accel_g", "g", 0.001f, 1, estimation.calib_still_accel_g),
    REAL("estimation.bias_track_tau_s", "s", 0, 10000, estimation.bias_track_tau_s),
    REAL("estimation.bias_track_max_rate_dps", "deg/s", 0, 100, estimation.bias_track_max_rate_dps),
    INT("estimation.level_at_start", "0|1", 0, 1, estimation.level_at_start),
    REAL("balance.rate_hz", "Hz", 50, 2000, balance.rate_hz),
    REAL("balance.kp_mm_s2_per_deg", "mm/s^2/deg", 0, 1e5f, balance.kp_mm_s2_per_deg),
    REAL("balance.kd_mm_s2_per_dps", "mm/s^2/(deg/s)", 0, 1e4f, balance.kd_mm_s2_per_dps),
    REAL("balance.max_accel_mm_s2", "mm/s^2", 10, 1e6f, balance.max_accel_mm_s2),
    REAL("balance.max_speed_mm_s", "mm/s", 10, 1e4f, balance.max_speed_mm_s),
    REAL("balance.speed_kp_deg_per_mm_s", "deg/(mm/s)", 0, 10, balance.speed_kp_deg_per_mm_s),
    REAL("balance.speed_ki_deg_per_mm", "deg/mm", 0, 10, balance.speed_ki_deg_per_mm),
    REAL("balance.speed_filter_tau_s", "s", 0, 10, balance.speed_filter_tau_s),
    REAL("balance.max_tilt_deg", "deg", 0, 45, balance.max_tilt_deg),
    REAL("balance.cruise_speed_mm_s", "mm/s", 0, 2000, balance.cruise_speed_mm_s),
    REAL("balance.cruise_accel_mm_s2", "mm/s^2", 1, 1e5f, balance.cruise_accel_mm_s2),
    REAL("balance.cruise_step_at_mm", "mm", 0, 1e6f, balance.cruise_step_at_mm),
    REAL("balance.cruise_step_speed_mm_s", "mm/s", 0, 2000, balance.cruise_step_speed_mm_s),
    REAL("balance.pitch_offset_deg", "deg", -20, 20, balance.pitch_offset_deg),
    REAL("safety.fall_deg", "deg", 5, 90, safety.fall_deg),
    REAL("safety.rearm_deg", "deg", 0.1f, 45, safety.rearm_deg),
    REAL("safety.rearm_time_s", "s", 0, 60, safety.rearm_time_s),
    REAL("safety.line_lost_timeout_s", "s", 0, 60, safety.line_lost_timeout_s),
    REAL("safety.steer_timeout_s", "s", 0.001f, 10, safety.steer_timeout_s),
    REAL("safety.steer_decay_tau_s", "s", 0.001f, 10, safety.steer_decay_tau_s),
    INT("hall.channels", "", 2, kMaxHallChannels, hall.channels),
    ARRAY("hall.positions_mm", "mm (+left)", -200, 200, hall.positions_mm, hall_len),
    CHOICE("hall.mode", "raw|calibrated", hall.mode),
    CHOICE("hall.logged", "steering|raw", hall.logged),
    REAL("hall.adc_full_scale_v", "V", 0.5f, 5, hall.adc_full_scale_v),
    INT("hall.adc_bits", "bits", 8, 16, hall.adc_bits),
    INT("hall.oversample", "conversions", 1, 256, hall.oversample),
    ARRAY("hall.null_v", "V", 0, 5, hall.null_v, hall_len),
    ARRAY("hall.gain_per_v", "1/V", -1000, 1000, hall.gain_per_v, hall_len),
    REAL("hall.noise_floor", "normalised", 0, 1, hall.noise_floor),
    REAL("hall.present_threshold", "normalised", 0, 10, hall.present_threshold),
    ARRAY("ir.positions_mm", "mm (+left)", -100, 100, ir.positions_mm, ir_len),
    INT("ir.line_level", "0|1", 0, 1, ir.line_level),
    REAL("ir.error_step_mm", "mm", 0.1f, 100, ir.error_step_mm),
    REAL("ir.lost_states", "states", 1, 10, ir.lost_states),
    INT("ir.use_derivative", "0|1", 0, 1, ir.use_derivative),
    REAL("steering.rate_hz", "Hz", 1, 1000, steering.rate_hz),
    REAL("steering.kp_mm_s_per_mm", "(mm/s)/mm", 0, 1000, steering.kp_mm_s_per_mm),
    REAL("steering.ki_mm_s_per_mm_s", "(mm/s)/(mm s)", 0, 1000, steering.ki_mm_s_per_mm_s),
    REAL("steering.kd_mm_s_per_mm_per_s", "(mm/s)/(mm/s)", 0, 100, steering.kd_mm_s_per_mm_per_s),
    REAL("steering.d_filter_tau_s", "s", 0, 10, steering.d_filter_tau_s),
    REAL("steering.max_mm_s", "mm/s", 0, 5000, steering.max_mm_s),
    CHOICE("steering.schedule", "fixed|error|speed", steering.schedule),
    REAL("steering.kp_far_mm_s_per_mm", "(mm/s)/mm", 0, 1000, steering.kp_far_mm_s_per_mm),
    REAL("steering.schedule_error_mm", "mm", 0.1f, 200, steering.schedule_error_mm),
    REAL("steering.schedule_speed_mm_s", "mm/s", 1, 2000, steering.schedule_speed_mm_s),
    REAL("steering.speed_scale_min", "", 0.05f, 1, steering.speed_scale_min),
    REAL("steering.speed_scale_max", "", 1, 10, steering.speed_scale_max),
    INT("route.entries", "", 0, kMaxRouteEntries, route.entries),
    ARRAY("route.tag_id", "id", 1, 16777216, route.tag_id, route_len),
    ARRAY("route.action", "0 centre|1 left|2 right|3 stop", 0, 3, route.action, route_len),
    ARRAY("route.tag_s_mm", "mm", 0, 1e6f, route.tag_s_mm, route_len),
    REAL("route.miss_margin_mm", "mm", 1, 1000, route.miss_margin_mm),
};

#undef REAL
#undef INT
#undef CHOICE
#undef ARRAY

int choice_count(const char* names) {
  int n = 1;
  for (const char* c = names; *c; ++c) n += *c == '|';
  return n;
}

}  // namespace

const ParamSpec* param_table(std::size_t* count) {
  *count = sizeof kTable / sizeof kTable[0];
  return kTable;
}

bool validate_params(const FirmwareParams& params, char* why, std::size_t why_size) {
  // The accessors take a mutable struct; reading through them changes nothing.
  FirmwareParams& p = const_cast<FirmwareParams&>(params);
  for (const ParamSpec& s : kTable) {
    switch (s.type) {
      case ParamType::real:
      case ParamType::real_array: {
        const float* v = s.real(p);
        for (int32_t i = 0; i < s.length(p); ++i) {
          if (!std::isfinite(v[i]) || v[i] < s.min || v[i] > s.max) {
            TextBuffer(why, why_size)
                .text(s.path)
                .text(": ")
                .real(v[i])
                .text(" outside [")
                .real(s.min)
                .text(", ")
                .real(s.max)
                .text("] ")
                .text(s.unit);
            return false;
          }
        }
        break;
      }
      case ParamType::integer: {
        int32_t v = *s.integer(p);
        if (static_cast<float>(v) < s.min || static_cast<float>(v) > s.max) {
          TextBuffer(why, why_size)
              .text(s.path)
              .text(": ")
              .integer(v)
              .text(" outside [")
              .real(s.min)
              .text(", ")
              .real(s.max)
              .text("]");
          return false;
        }
        break;
      }
      case ParamType::choice: {
        int32_t v = *s.integer(p);
        if (v < 0 || v >= choice_count(s.choices)) {
          TextBuffer(why, why_size).text(s.path).text(": ").integer(v).text(" is not one of ").text(s.choices);
          return false;
        }
        break;
      }
    }
  }
  if (params.motor.forward_sign != 1.0f && params.motor.forward_sign != -1.0f) {
    TextBuffer(why, why_size).text("motor.forward_sign: must be +1 or -1");
    return false;
  }
  if (params.imu.axis_sign != 1.0f && params.imu.axis_sign != -1.0f) {
    TextBuffer(why, why_size).text("imu.axis_sign: must be +1 or -1");
    return false;
  }
  return true;
}

float steering_kp(const SteeringParams& s, float error_mm, float speed_mm_s) {
  if (s.schedule == static_cast<int32_t>(SteeringSchedule::speed)) {
    const float scale = std::fabs(speed_mm_s) / s.schedule_speed_mm_s;
    return s.kp_mm_s_per_mm * std::fmin(std::fmax(scale, s.speed_scale_min), s.speed_scale_max);
  }
  if (s.schedule != static_cast<int32_t>(SteeringSchedule::error)) return s.kp_mm_s_per_mm;
  const float share = std::fmin(std::fabs(error_mm) / s.schedule_error_mm, 1.0f);
  return s.kp_mm_s_per_mm + (s.kp_far_mm_s_per_mm - s.kp_mm_s_per_mm) * share;
}

float steps_per_mm(const FirmwareParams& p) {
  const float steps_per_rev = static_cast<float>(p.motor.full_steps_per_rev * p.motor.microsteps);
  return steps_per_rev / (2.0f * 3.14159265358979f * p.geometry.wheel_radius_mm);
}

}  // namespace magnav::fw
