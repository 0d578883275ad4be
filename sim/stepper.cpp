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
  for (int k = 0; k < kMaxMicrosteps; ++k)
    has_offsets_ = has_offsets_ || offset_rad_[static_cast<std::size_t>(k)] != 0.0;
  for (int64_t j = 0; j < 2 * microsteps_ && j < 2 * kMaxMicrosteps; ++j) {
    offset_prefix_[static_cast<std::size_t>(j + 1)] =
        offset_prefix_[static_cast<std::size_t>(j)] + offset_rad_[static_cast<std::size_t>(j % microsteps_)];
  }
}

void stepper_command_rate(StepperState& s, double sps, double at_s, double now_s) {
  if (at_s <= now_s) {
    s.rate_sps = sps;
    return;
  }
  s.next_rate_sps = sps;
  s.rate_switch_s = at_s;
}

void stepper_advance(StepperState& s, double now_s, double dt) {
  if (s.rate_switch_s - now_s <= dt) {
    s.phase_steps = stepper_phase_after_steps(s, now_s, dt);
    s.rate_sps = s.next_rate_sps;
    s.rate_switch_s = INFINITY;
  } else {
    s.phase_steps += s.rate_sps * dt;
  }
  s.steps = static_cast<int64_t>(std::floor(s.phase_steps));
}

}  // namespace magnav::sim
