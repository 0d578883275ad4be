#include "firmware/safety.hpp"

namespace magnav::fw {

namespace {
float absf(float v) { return v < 0.0f ? -v : v; }
}  // namespace

void SafetyMonitor::configure(const SafetyParams& s, int32_t imu_fail_ticks) {
  p_ = s;
  imu_fail_ticks_ = imu_fail_ticks;
}

SafetyState SafetyMonitor::update(bool imu_ok, float pitch_deg, float dt_s) {
  imu_failures_ = imu_ok ? 0 : imu_failures_ + 1;
  if (imu_failures_ >= imu_fail_ticks_) {
    state_ = SafetyState::imu_fault;
    return state_;
  }
  switch (state_) {
    case SafetyState::calibrating:
      break;
    case SafetyState::imu_fault:
      // A good read ends the fault; re-arming still needs the upright hold below.
      if (imu_ok) state_ = SafetyState::fallen;
      upright_s_ = 0.0f;
      break;
    case SafetyState::armed:
      if (absf(pitch_deg) > p_.fall_deg) {
        state_ = SafetyState::fallen;
        upright_s_ = 0.0f;
      }
      break;
    case SafetyState::fallen:
      upright_s_ = absf(pitch_deg) <= p_.rearm_deg ? upright_s_ + dt_s : 0.0f;
      if (upright_s_ >= p_.rearm_time_s) state_ = SafetyState::armed;
      break;
  }
  return state_;
}

}  // namespace magnav::fw
