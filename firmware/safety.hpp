// Safety state of the balance task. Fall: |pitch| beyond fall_deg disarms (drivers off,
// integrators reset); the robot re-arms only after it has been near upright (within
// rearm_deg) for rearm_time_s. IMU: a run of failed reads disarms at once.
#pragma once

#include <cstdint>

#include "firmware/params.hpp"

namespace magnav::fw {

enum class SafetyState : uint8_t { calibrating, armed, fallen, imu_fault };

class SafetyMonitor {
 public:
  void configure(const SafetyParams& s, int32_t imu_fail_ticks);
  // Call once calibration is done; the robot arms once it is upright.
  void calibration_done() {
    state_ = SafetyState::fallen;
    upright_s_ = 0.0f;
  }
  // Returns the state after this tick.
  SafetyState update(bool imu_ok, float pitch_deg, float dt_s);
  SafetyState state() const { return state_; }
  bool armed() const { return state_ == SafetyState::armed; }

 private:
  SafetyParams p_;
  int32_t imu_fail_ticks_ = 3;
  int32_t imu_failures_ = 0;
  float upright_s_ = 0.0f;
  SafetyState state_ = SafetyState::calibrating;
};

}  // namespace magnav::fw
