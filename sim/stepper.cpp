#include "sim/stepper.hpp"

#include <cmath>

namespace magnav::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;
double steps_per_rev(const StepperParams& p) { return static_cast<double>(p.full_steps_per_rev * p.microsteps); }
}  // namespace

void stepper_advance(StepperState& s, double dt_s) {
  s.phase_steps += s.rate_sps * dt_s;
  s.steps = static_cast<int64_t>(std::floor(s.phase_steps));
}

double stepper_commanded_angle_rad(const StepperParams& p, const StepperState& s) {
  return static_cast<double>(s.steps) * kTwoPi / steps_per_rev(p);
}

double stepper_commanded_angle_after_rad(const StepperParams& p, const StepperState& s, double t_s) {
  return std::floor(s.phase_steps + s.rate_sps * t_s) * kTwoPi / steps_per_rev(p);
}

double stepper_pullout_torque_nm(const StepperParams& p, double speed_rad_s) {
  const double w = speed_rad_s / p.corner_speed_rad_s;
  return p.holding_torque_nm / std::sqrt(1.0 + w * w);
}

double stepper_electrical_lag_rad(const StepperParams& p, const StepperState& s, double alpha) {
  return p.rotor_teeth * (stepper_commanded_angle_rad(p, s) - alpha);
}

double stepper_torque_from_sin_lag_nm(const StepperParams& p, const StepperState& s, double sin_lag, double alpha_dot) {
  if (!s.enabled) return -p.free_drag_nm_s * alpha_dot;
  const double cmd_rate = s.rate_sps * kTwoPi / steps_per_rev(p);
  return stepper_pullout_torque_nm(p, alpha_dot) * sin_lag - p.damping_nm_s * (alpha_dot - cmd_rate);
}

double stepper_torque_nm(const StepperParams& p, const StepperState& s, double alpha, double alpha_dot) {
  return stepper_torque_from_sin_lag_nm(p, s, std::sin(stepper_electrical_lag_rad(p, s, alpha)), alpha_dot);
}

int64_t stepper_full_steps_lost(const StepperParams& p, const StepperState& s, double alpha) {
  const double cycles = (stepper_commanded_angle_rad(p, s) - alpha) * p.rotor_teeth / kTwoPi;
  return 4 * static_cast<int64_t>(std::llround(cycles));
}

}  // namespace magnav::sim
