#include "sim/imu_model.hpp"

#include <algorithm>
#include <cmath>

namespace magnav::sim {

namespace {
constexpr double kG = 9.81;
constexpr double kRadToDeg = 57.29577951308232;

int16_t quantise(double v, double lsb_per_unit) {
  return static_cast<int16_t>(std::clamp(std::lround(v * lsb_per_unit), -32768L, 32767L));
}
}  // namespace

void ImuModel::init(const ImuParams& p, Rng rng) {
  p_ = p;
  rng_ = rng;
  bias_dps_ = rng_.normal(0.0, p.gyro_bias_sigma_dps);
  primed_ = false;
}

void ImuModel::update(const ImuKinematics& k, double dt) {
  const double h = p_.height_m, s = std::sin(k.theta), c = std::cos(k.theta);
  // Acceleration of the sensor point in the sagittal plane (forward, up).
  const double a_fwd = k.axle_accel_m_s2 + h * (c * k.theta_ddot - s * k.theta_dot * k.theta_dot);
  const double a_up = -h * (s * k.theta_ddot + c * k.theta_dot * k.theta_dot);
  // Specific force = a - g, seen in the body frame.
  const double f_fwd = a_fwd, f_up = a_up + kG;
  double ax = (f_fwd * c - f_up * s) / kG;
  double az = (f_fwd * s + f_up * c) / kG;
  // White noise sampled at this step's rate, before the DLPF narrows it.
  const double bw = 0.5 / dt;
  const double vib = k.motors_on ? p_.vibration_g_rms * std::sqrt(bw / p_.dlpf_hz) : 0.0;
  ax += rng_.normal(0.0, p_.accel_noise_g_rthz * std::sqrt(bw)) + rng_.normal(0.0, vib);
  az += rng_.normal(0.0, p_.accel_noise_g_rthz * std::sqrt(bw)) + rng_.normal(0.0, vib);
  bias_dps_ += rng_.normal(0.0, p_.gyro_bias_walk_dps_rts * std::sqrt(dt));
  double gy = k.theta_dot * kRadToDeg + bias_dps_ + p_.gyro_g_sensitivity_dps_per_g * (ax) +
              rng_.normal(0.0, p_.gyro_noise_dps_rthz * std::sqrt(bw));
  if (!primed_) {
    ax_g_ = ax, az_g_ = az, gy_dps_ = gy;
    primed_ = true;
  }
  const double a = dt / (dt + 1.0 / (2.0 * 3.14159265358979 * p_.dlpf_hz));
  ax_g_ += a * (ax - ax_g_);
  az_g_ += a * (az - az_g_);
  gy_dps_ += a * (gy - gy_dps_);
}

bool ImuModel::read(fw::ImuRaw& out) {
  if (p_.read_failure_probability > 0.0 && rng_.uniform() < p_.read_failure_probability) return false;
  out.ax = quantise(ax_g_, p_.accel_lsb_per_g);
  out.ay = 0;
  out.az = quantise(az_g_, p_.accel_lsb_per_g);
  out.gx = 0;
  out.gy = quantise(gy_dps_, p_.gyro_lsb_per_dps);
  out.gz = 0;
  return true;
}

}  // namespace magnav::sim
