#include "firmware/mixer.hpp"

namespace magnav::fw {

namespace {
float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
}  // namespace

StepRates mix_to_step_rates(float common_mm_s, float steering_mm_s, const FirmwareParams& p) {
  const float k = steps_per_mm(p) * p.motor.forward_sign;
  const float lim = p.motor.max_step_rate_sps;
  StepRates r;
  r.left_sps = clampf((common_mm_s + steering_mm_s) * k, -lim, lim);
  r.right_sps = clampf((common_mm_s - steering_mm_s) * k, -lim, lim);
  return r;
}

void StepOdometry::configure(const FirmwareParams& p) {
  mm_per_step_ = p.motor.forward_sign / steps_per_mm(p);
  track_width_mm_ = p.geometry.track_width_mm;
}

void StepOdometry::update(const StepRates& rates, float dt_s) {
  steps_left_ += static_cast<double>(rates.left_sps) * dt_s;
  steps_right_ += static_cast<double>(rates.right_sps) * dt_s;
}

float StepOdometry::distance_mm() const {
  const float travel = static_cast<float>(0.5 * (steps_left_ + steps_right_)) * mm_per_step_;
  // Without a set distance the travel is returned as it is (a -0 stays -0 in the log).
  return offset_mm_ == 0.0f ? travel : travel + offset_mm_;
}

void StepOdometry::set_distance_mm(float d) {
  offset_mm_ = 0.0f;
  offset_mm_ = d - distance_mm();
}

float StepOdometry::heading_rad() const {
  return static_cast<float>(steps_right_ - steps_left_) * mm_per_step_ / track_width_mm_;
}

}  // namespace magnav::fw
