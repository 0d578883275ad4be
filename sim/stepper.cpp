#include "sim/stepper.hpp"

#include <cmath>

namespace magnav::sim {

StepperAngleTable::StepperAngleTable(const StepperParams& p)
    : rad_per_step_(stepper_rad_per_step(p)),
      microsteps_(p.microsteps),
      mask_((p.microsteps & (p.microsteps - 1)) == 0 ? p.microsteps - 1 : -1) {
  for (int k = 0; k < p.microsteps && k < kMaxMicrosteps; ++k) {
    offset_rad_[static_cast<std::size_t>(k)] = stepper_angle_of_steps_rad(p, k) - k * rad_per_step_;
  }
  while ((int64_t{1} << shift_) < microsteps_) ++shift_;
  for (int k = 0; k < kMaxMicrosteps; ++k) has_offsets_ = has_offsets_ || offset_rad_[static_cast<std::size_t>(k)] != 0.0;
  for (int64_t j = 0; j < 2 * microsteps_ && j < 2 * kMaxMicrosteps; ++j) {
    offset_prefix_[static_cast<std::size_t>(j + 1)] = offset_prefix_[static_cast<std::size_t>(j)] + offset_rad_[static_cast<std::size_t>(j % microsteps_)];
  }
}

void stepper_advance(StepperState& s, double dt_s) {
  s.phase_steps += s.rate_sps * dt_s;
  s.steps = static_cast<int64_t>(std::floor(s.phase_steps));
}

double stepper_commanded_angle_rad(const StepperParams& p, const StepperState& s) {
  return stepper_angle_of_steps_rad(p, static_cast<double>(s.steps));
}

double stepper_electrical_lag_rad(const StepperParams& p, const StepperState& s, double alpha) {
  return p.rotor_teeth * (stepper_commanded_angle_rad(p, s) - alpha);
}

double stepper_torque_nm(const StepperParams& p, const StepperState& s, double alpha, double alpha_dot) {
  return stepper_torque_from_sin_lag_nm(p, s, std::sin(stepper_electrical_lag_rad(p, s, alpha)), alpha_dot);
}

int64_t stepper_full_steps_lost(const StepperParams& p, const StepperState& s, double alpha) {
  return stepper_full_steps_of_lag(stepper_electrical_lag_rad(p, s, alpha));
}

}  // namespace magnav::sim
