#include "sim/imu_model.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry.hpp"
#include "core/round.hpp"

namespace magnav::sim {

namespace {
// The accelerometer's unit: it reports specific force in g (16384 LSB/g at +-2 g), taken as
// 9.81 m/s^2 as the plant's default gravity is, so that a level board on the default plant
// reads 1 g. The force it feels is the plant's own gravity (a scenario may change it).
constexpr double kOneG_m_s2 = 9.81;

int16_t quantise(double v, double lsb_per_unit) {
  return static_cast<int16_t>(std::clamp(round_half_away(v * lsb_per_unit), int64_t{-32768}, int64_t{32767}));
}
}  // namespace

void ImuModel::init(const ImuParams& p, double gravity_m_s2, Rng rng) {
  p_ = p;
  gravity_m_s2_ = gravity_m_s2;
  rng_ = rng;
  bias_dps_ = rng_.normal(0.0, p.gyro_bias_sigma_dps);
  primed_ = false;
}

void ImuModel::update(const ImuKinematics& k, double dt) {
  const double h = p_.height_m, s = k.theta_sc.s, c = k.theta_sc.c;
  // Acceleration of the sensor point in the sagittal plane (forward, up).
  const double a_fwd = k.axle_accel_m_s2 + h * (c * k.theta_ddot - s * k.theta_dot * k.theta_dot);
  const double a_up = -h * (s * k.theta_ddot + c * k.theta_dot * k.theta_dot);
  // Specific force = a - g, seen in the body frame.
  const double f_fwd = a_fwd, f_up = a_up + gravity_m_s2_;
  // In the sensor's frame: the body's, tilted by the mounting error.
  const double tilt = k.theta + p_.mount_pitch_deg / kRadToDeg;
  const double ss = p_.mount_pitch_deg == 0.0 ? s : std::sin(tilt), cc = p_.mount_pitch_deg == 0.0 ? c : std::cos(tilt);
  const double ax0 = (f_fwd * cc - f_up * ss) / kOneG_m_s2;
  const double az0 = (f_fwd * ss + f_up * cc) / kOneG_m_s2;
  const double ax = ax0 + p_.accel_cross_axis * az0, az = az0 + p_.accel_cross_axis * ax0;
  const double gy = k.theta_dot * kRadToDeg + p_.gyro_g_sensitivity_dps_per_g * ax;
  if (!primed_) {
    ax_g_ = ax, az_g_ = az, gy_dps_ = gy;
    primed_ = true;
  }
  // The DLPF on the motion; noise is added at read time (see read()).
  // Exact for a first-order low-pass over a step: the result does not depend on the step.
  // (Steps come in a few lengths: the gain is computed again only when the length changes.)
  if (dt != dlpf_dt_s_) dlpf_dt_s_ = dt, dlpf_gain_ = -std::expm1(-dt * 2.0 * 3.14159265358979 * p_.dlpf_hz);
  const double a = dlpf_gain_;
  ax_g_ += a * (ax - ax_g_);
  az_g_ += a * (az - az_g_);
  gy_dps_ += a * (gy - gy_dps_);
  motors_on_ = k.motors_on;
  since_read_s_ += dt;
}

bool ImuModel::read(fw::ImuRaw& out) {
  if (p_.read_failure_probability > 0.0 && rng_.uniform() < p_.read_failure_probability) return false;
  // White noise through the first-order DLPF has the variance of its noise bandwidth,
  // pi/2 fc; its correlation time (1/(2 pi fc) = 3.6 ms at 44 Hz) is under the 5 ms between
  // reads, so independent draws per read are the same process, 15x cheaper than per step.
  const double enbw = 3.14159265358979 / 2 * p_.dlpf_hz;
  const double vib = motors_on_ ? p_.vibration_g_rms : 0.0;
  const double sa = std::sqrt(p_.accel_noise_g_rthz * p_.accel_noise_g_rthz * enbw + vib * vib);
  bias_dps_ += rng_.normal(0.0, p_.gyro_bias_walk_dps_rts * std::sqrt(since_read_s_));
  since_read_s_ = 0.0;
  out.ax = quantise(ax_g_ + rng_.normal(0.0, sa), p_.accel_lsb_per_g);
  out.ay = 0;
  out.az = quantise(az_g_ + rng_.normal(0.0, sa), p_.accel_lsb_per_g);
  out.gx = 0;
  out.gy =
      quantise(gy_dps_ + bias_dps_ + rng_.normal(0.0, p_.gyro_noise_dps_rthz * std::sqrt(enbw)), p_.gyro_lsb_per_dps);
  out.gz = 0;
  return true;
}

}  // namespace magnav::sim
