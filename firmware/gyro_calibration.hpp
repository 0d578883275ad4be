// Gyro bias at start-up: average N samples while the robot is held still; if it moves
// (gyro or accelerometer spread beyond thresholds) start over. Afterwards a slow
// tracker follows the bias drift: while balancing the mean pitch rate is zero.
#pragma once

#include <cstdint>

namespace magnav::fw {

struct GyroCalibrationConfig {
  int32_t samples = 200;
  float still_gyro_dps = 2.0f;  // max |rate - first rate| while still
  float still_accel_g = 0.05f;  // max |accel - first accel| while still
};

class GyroCalibrator {
 public:
  void configure(const GyroCalibrationConfig& c) {
    cfg_ = c;
    restart();
  }
  void restart();
  // Feeds one raw sample (deg/s, g). Returns true once calibrated.
  bool add(float gyro_dps, float accel_x_g, float accel_z_g);
  bool done() const { return done_; }
  float bias_dps() const { return bias_dps_; }
  // The accelerometer's mean tilt over the window that calibrated (deg, atan2(-ax, az)).
  float held_tilt_deg() const { return held_tilt_deg_; }
  int32_t restarts() const { return restarts_; }

 private:
  GyroCalibrationConfig cfg_;
  int32_t count_ = 0;
  int32_t restarts_ = 0;
  double sum_ = 0.0, sum_ax_ = 0.0, sum_az_ = 0.0;
  float first_gyro_ = 0.0f, first_ax_ = 0.0f, first_az_ = 0.0f;
  float bias_dps_ = 0.0f, held_tilt_deg_ = 0.0f;
  bool done_ = false;
};

// Follows slow bias drift: bias += (rate - bias) * dt / tau, fed with the raw rate only
// while the robot is balanced and calm.
class GyroBiasTracker {
 public:
  void configure(float tau_s) { tau_s_ = tau_s; }
  void reset(float bias_dps) { bias_dps_ = bias_dps; }
  void update(float raw_rate_dps, float dt_s) {
    if (tau_s_ > 0.0f) bias_dps_ += (raw_rate_dps - bias_dps_) * dt_s / tau_s_;
  }
  float bias_dps() const { return bias_dps_; }

 private:
  float tau_s_ = 60.0f;
  float bias_dps_ = 0.0f;
};

}  // namespace magnav::fw
