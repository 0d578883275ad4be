// MPU6050 on the body, h above the axle: the accelerometer reads the specific force of
// its own mounting point (gravity, the axle's acceleration, and the tangential and
// centripetal terms h theta'' and h theta'^2) in the tilted body frame; the gyro reads the
// pitch rate plus a bias that starts random and wanders. Both get white noise, the
// accelerometer the steppers' vibration while the drivers are on, then a first-order DLPF
// and 16-bit quantisation at the configured full scale.
#pragma once

#include "firmware/hal.hpp"
#include "sim/rng.hpp"
#include "sim/sincos_step.hpp"

namespace magnav::sim {

struct ImuParams {
  double height_m = 0.02;
  double gyro_noise_dps_rthz = 0.005;
  double gyro_bias_sigma_dps = 2.0;  // unit-to-unit zero-rate offset
  double gyro_bias_walk_dps_rts = 0.002;
  double gyro_g_sensitivity_dps_per_g = 0.1;
  double accel_noise_g_rthz = 400e-6;
  double vibration_g_rms = 0.02;  // stepper vibration in the readings (after the DLPF)
  double dlpf_hz = 44.0;
  double accel_lsb_per_g = 16384.0;
  double gyro_lsb_per_dps = 131.0;
  double read_failure_probability = 0.0;
  // The board as mounted: tilted on the chassis by this much about the pitch axis (the
  // firmware's upright is then off by it), and the accelerometer's cross-axis sensitivity
  // (each axis reads this fraction of the other; MPU6050: +-2 %).
  double mount_pitch_deg = 0.0;
  double accel_cross_axis = 0.0;
};

// The body's motion at one instant, as the IMU needs it.
struct ImuKinematics {
  double theta = 0, theta_dot = 0, theta_ddot = 0;  // rad, rad/s, rad/s^2
  double axle_accel_m_s2 = 0;                       // forward
  bool motors_on = false;
  SinCos theta_sc = {};  // sin and cos of theta, carried by the caller
};

class ImuModel {
 public:
  // gravity_m_s2: the plant's, the force a board at rest feels.
  void init(const ImuParams& p, double gravity_m_s2, Rng rng);
  // Advances the DLPF by dt with the truth at the end of the step.
  void update(const ImuKinematics& k, double dt_s);
  // What a register read returns now; false for a failed I2C transaction.
  bool read(fw::ImuRaw& out);
  double gyro_bias_dps() const { return bias_dps_; }

 private:
  ImuParams p_;
  double gravity_m_s2_ = 9.81;
  Rng rng_;
  double bias_dps_ = 0;
  double ax_g_ = 0, az_g_ = 1, gy_dps_ = 0;  // the motion after the DLPF, noise-free
  double since_read_s_ = 0.0;
  double dlpf_dt_s_ = -1.0, dlpf_gain_ = 0.0;  // the filter's gain for the last step length
  bool motors_on_ = false;
  bool primed_ = false;
};

}  // namespace magnav::sim
