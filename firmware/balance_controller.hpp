// The balance cascade of the strong ESP32 stepper robots. Outer: a PI on forward speed
// sets the pitch the robot should lean at (clamped). Inner: a PD on pitch commands wheel
// ACCELERATION, which is integrated into the common wheel speed (the steppers follow
// speed, not torque), with acceleration and speed limits.
//
// Sign conventions: pitch > 0 leans toward +x (forward); to catch a forward lean the
// wheels accelerate forward, so accel = kp (pitch - target) + kd pitch_rate.
#pragma once

#include "firmware/params.hpp"
#include "firmware/pid.hpp"

namespace magnav::fw {

class BalanceController {
 public:
  void configure(const BalanceParams& p);
  // speed_measured_mm_s: ground speed estimate; returns the common wheel speed, mm/s.
  float update(float pitch_deg, float pitch_rate_dps, float speed_cmd_mm_s, float speed_measured_mm_s, float dt_s);
  void reset();
  float wheel_speed_mm_s() const { return wheel_speed_mm_s_; }
  float target_pitch_deg() const { return target_pitch_deg_; }
  // The wheel acceleration commanded by the last update, mm/s^2.
  float accel_mm_s2() const { return accel_mm_s2_; }

 private:
  BalanceParams p_;
  Pid speed_pid_;
  float wheel_speed_mm_s_ = 0.0f;
  float target_pitch_deg_ = 0.0f;
  float accel_mm_s2_ = 0.0f;
};

}  // namespace magnav::fw
