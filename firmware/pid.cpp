#include "firmware/pid.hpp"

namespace magnav::fw {

namespace {
float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
}  // namespace

float Pid::update(float setpoint, float measurement, float dt_s) {
  const float error = setpoint - measurement;
  if (!primed_) {
    prev_measurement_ = measurement;
    primed_ = true;
  }
  // Derivative of -measurement: a setpoint step moves only P and I.
  float d_raw = dt_s > 0.0f ? -(measurement - prev_measurement_) / dt_s : 0.0f;
  prev_measurement_ = measurement;
  if (g_.d_filter_tau_s > 0.0f && dt_s > 0.0f) {
    const float a = dt_s / (g_.d_filter_tau_s + dt_s);
    d_filtered_ += a * (d_raw - d_filtered_);
  } else {
    d_filtered_ = d_raw;
  }
  const float p = g_.kp * error;
  const float d = g_.kd * d_filtered_;
  // Integrate only while that does not push further into saturation.
  const float candidate = integral_ + g_.ki * error * dt_s;
  const float unclamped = p + candidate + d;
  const bool pushes_high = unclamped > g_.out_max && candidate > integral_;
  const bool pushes_low = unclamped < g_.out_min && candidate < integral_;
  if (!pushes_high && !pushes_low) integral_ = candidate;
  integral_ = clampf(integral_, g_.out_min, g_.out_max);
  output_ = clampf(p + integral_ + d, g_.out_min, g_.out_max);
  return output_;
}

void Pid::reset() {
  integral_ = 0.0f;
  d_filtered_ = 0.0f;
  output_ = 0.0f;
  primed_ = false;
}

}  // namespace magnav::fw
