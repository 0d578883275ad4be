#include "firmware/gyro_calibration.hpp"

#include "firmware/atan2.hpp"

namespace magnav::fw {

namespace {
float absf(float v) { return v < 0.0f ? -v : v; }
}  // namespace

void GyroCalibrator::restart() {
  count_ = 0;
  sum_ = sum_ax_ = sum_az_ = 0.0;
  done_ = false;
}

bool GyroCalibrator::add(float gyro_dps, float ax_g, float az_g) {
  if (done_) return true;
  if (count_ == 0) {
    first_gyro_ = gyro_dps;
    first_ax_ = ax_g;
    first_az_ = az_g;
  } else if (absf(gyro_dps - first_gyro_) > cfg_.still_gyro_dps || absf(ax_g - first_ax_) > cfg_.still_accel_g ||
             absf(az_g - first_az_) > cfg_.still_accel_g) {
    // Moved: this sample starts a new window.
    ++restarts_;
    count_ = 0;
    sum_ = sum_ax_ = sum_az_ = 0.0;
    first_gyro_ = gyro_dps;
    first_ax_ = ax_g;
    first_az_ = az_g;
  }
  sum_ += gyro_dps;
  sum_ax_ += ax_g;
  sum_az_ += az_g;
  ++count_;
  if (count_ >= cfg_.samples) {
    bias_dps_ = static_cast<float>(sum_ / count_);
    held_tilt_deg_ =
        atan2_rad(static_cast<float>(-sum_ax_ / count_), static_cast<float>(sum_az_ / count_)) * kRadToDegF;
    done_ = true;
  }
  return done_;
}

}  // namespace magnav::fw
