// Pitch from the MPU6050: the gyro integrates (good short-term, drifts), the
// accelerometer's gravity direction anchors (good long-term, shaken by the steppers).
// The blend alpha = tau / (tau + dt), from the measured dt of each tick, makes tau the
// crossover time constant: the filter behaves the same at any loop rate and under jitter.
#pragma once

namespace magnav::fw {

class ComplementaryFilter {
 public:
  static float alpha(float tau_s, float dt_s) { return tau_s / (tau_s + dt_s); }
  void reset(float pitch_deg) { pitch_deg_ = pitch_deg; }
  // gyro_rate_dps: bias-corrected pitch rate; accel_pitch_deg: atan2(-ax, az).
  float update(float gyro_rate_dps, float accel_pitch_deg, float dt_s, float tau_s) {
    const float a = alpha(tau_s, dt_s);
    pitch_deg_ = a * (pitch_deg_ + gyro_rate_dps * dt_s) + (1.0f - a) * accel_pitch_deg;
    return pitch_deg_;
  }
  float pitch_deg() const { return pitch_deg_; }

 private:
  float pitch_deg_ = 0.0f;
};

}  // namespace magnav::fw
