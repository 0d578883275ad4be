#include "firmware/balance_controller.hpp"

namespace magnav::fw {

namespace {
float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
}  // namespace

void BalanceController::configure(const BalanceParams& p) {
  p_ = p;
  PidGains g;
  g.kp = p.speed_kp_deg_per_mm_s;
  g.ki = p.speed_ki_deg_per_mm;
  g.out_min = -p.max_tilt_deg;
  g.out_max = p.max_tilt_deg;
  speed_pid_.set_gains(g);
}

float BalanceController::update(float pitch_deg, float pitch_rate_dps, float speed_cmd_mm_s, float speed_measured_mm_s,
                                float dt_s) {
  // Too slow -> lean forward: the target pitch rises with the speed error.
  target_pitch_deg_ = p_.pitch_offset_deg + speed_pid_.update(speed_cmd_mm_s, speed_measured_mm_s, dt_s);
  float accel = p_.kp_mm_s2_per_deg * (pitch_deg - target_pitch_deg_) + p_.kd_mm_s2_per_dps * pitch_rate_dps;
  accel = clampf(accel, -p_.max_accel_mm_s2, p_.max_accel_mm_s2);
  const float before = wheel_speed_mm_s_;
  wheel_speed_mm_s_ = clampf(wheel_speed_mm_s_ + accel * dt_s, -p_.max_speed_mm_s, p_.max_speed_mm_s);
  accel_mm_s2_ = dt_s > 0.0f ? (wheel_speed_mm_s_ - before) / dt_s : 0.0f;
  return wheel_speed_mm_s_;
}

void BalanceController::reset() {
  speed_pid_.reset();
  wheel_speed_mm_s_ = 0.0f;
  accel_mm_s2_ = 0.0f;
  target_pitch_deg_ = p_.pitch_offset_deg;
}

}  // namespace magnav::fw
