#include "firmware/ir_estimator.hpp"

namespace magnav::fw {

LineEstimate IrEstimator::update(uint32_t inputs) {
  const uint32_t level = p_.line_level ? 1u : 0u;
  const bool left = ((inputs >> 0) & 1u) == level;
  const bool right = ((inputs >> 1) & 1u) == level;
  LineEstimate est;
  est.present = left || right;
  if (left && right) {
    state_ = 0;
  } else if (left) {
    state_ = 1;
    last_side_ = 1;
  } else if (right) {
    state_ = -1;
    last_side_ = -1;
  } else {
    state_ = 0;
  }
  float states = static_cast<float>(state_);
  if (!est.present) states = static_cast<float>(last_side_) * p_.lost_states;
  est.line_mm = states * p_.error_step_mm;
  est.strength = est.present ? 1.0f : 0.0f;
  return est;
}

}  // namespace magnav::fw
