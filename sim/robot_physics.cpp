#include "sim/robot_physics.hpp"

#include <cmath>

namespace magnav::sim {

RobotPhysics::RobotPhysics(const Scenario& sc, Rng imu_rng, Rng floor_rng)
    : sc_(sc), floor_(sc.environment.floor, floor_rng) {
  imu_.init(sc.robot.imu, imu_rng);
  const Pose2 start = track_pose_at(sc.track, sc.start_s_mm);
  const double back_mm = sc.robot.geometry.lookahead_mm;
  const Vec2 axle = start.position - back_mm * unit_from_heading(start.heading_rad);
  x_.x = axle.x_mm / 1000.0;
  x_.y = axle.y_mm / 1000.0;
  x_.psi = start.heading_rad;
}

MountedPoint RobotPhysics::mounted(double forward_mm, double lateral_mm) const {
  const double r_mm = sc_.robot.plant.wheel_radius_m * 1000.0;
  const double z = sc_.robot.geometry.mount_height_mm - r_mm;  // below the axle: negative
  const double s = std::sin(x_.theta), c = std::cos(x_.theta);
  const double fwd = forward_mm * c + z * s;
  const Vec2 axle{x_.x * 1000.0, x_.y * 1000.0};
  MountedPoint m;
  m.floor = axle + fwd * unit_from_heading(x_.psi) + lateral_mm * left_normal(x_.psi);
  m.height_mm = r_mm - forward_mm * s + z * c;
  return m;
}

void RobotPhysics::rk4_step(double dt) {
  // The floor's unevenness acts as a radius mismatch that changes over centimetres: held
  // over the step (0.3 mm of travel at 500 Hz), the plant's own mismatch plus the floor's.
  PlantParams pp = sc_.robot.plant;
  pp.wheel_radius_mismatch += floor_.radius_mismatch();
  const StepperParams& sp = sc_.robot.stepper;
  // Accelerations for the IMU as mean changes over the step: an RK stage's derivative is
  // not the motion's (with the stiff stepper spring it is biased).
  const double v0 = forward_speed_m_s(pp, x_), w0 = x_.theta_dot;
  // The STEP pulses land inside the step: each stage sees the command of its own time
  // (the staircase), its electrical lag rotated from the step start's.
  const PlantState x0 = x_;
  const double cmd0[2] = {stepper_commanded_angle_rad(sp, stepper_[0]), stepper_commanded_angle_rad(sp, stepper_[1])};
  const SinCos lag0[2] = {sincos_of(stepper_electrical_lag_rad(sp, stepper_[0], x0.alpha_l)),
                          sincos_of(stepper_electrical_lag_rad(sp, stepper_[1], x0.alpha_r))};
  const auto torque = [&](int m, double alpha, double alpha0, double alpha_dot, double t) {
    const double moved = stepper_commanded_angle_after_rad(sp, stepper_[m], t) - cmd0[m] - (alpha - alpha0);
    return stepper_torque_from_sin_lag_nm(sp, stepper_[m], sincos_rotated(lag0[m], sp.rotor_teeth * moved).s, alpha_dot);
  };
  x_ = plant_rk4_step(pp, x_, dt, [&](const PlantState& s, double t, double& tl, double& tr) {
    tl = torque(0, s.alpha_l, x0.alpha_l, s.alpha_dot_l, t);
    tr = torque(1, s.alpha_r, x0.alpha_r, s.alpha_dot_r, t);
  });
  theta_ddot_ = (x_.theta_dot - w0) / dt;
  axle_accel_ = (forward_speed_m_s(pp, x_) - v0) / dt;
  // What each wheel rolled (its angle over the floor: relative to the body plus the pitch).
  const double r_mm = pp.wheel_radius_m * 1000.0, pitched = x_.theta - x0.theta;
  floor_.roll((x_.alpha_l - x0.alpha_l + pitched) * r_mm, (x_.alpha_r - x0.alpha_r + pitched) * r_mm);
}

void RobotPhysics::advance_to(double t_target) {
  const double h = 1.0 / sc_.physics_rate_hz;
  // Equal steps of at most h that land on the target: no sliver steps before events.
  const double gap = t_target - t_s_;
  if (gap <= 1e-12) return;
  const int n = static_cast<int>(std::ceil(gap / h - 1e-9));
  const double dt = gap / n;
  for (int k = 0; k < n; ++k) {
    if (!held_) rk4_step(dt);
    stepper_advance(stepper_[0], dt);
    stepper_advance(stepper_[1], dt);
    if (held_) {
      // Held upright by hand: the body does not move; the wheels follow their commands.
      const StepperParams& sp = sc_.robot.stepper;
      x_.alpha_l = stepper_commanded_angle_rad(sp, stepper_[0]);
      x_.alpha_r = stepper_commanded_angle_rad(sp, stepper_[1]);
      axle_accel_ = theta_ddot_ = 0.0;
    }
    t_s_ += dt;
    imu_.update({x_.theta, x_.theta_dot, theta_ddot_, axle_accel_, stepper_[0].enabled}, dt);
  }
  t_s_ = t_target;
}

void RobotPhysics::release(double pitch_rad) {
  held_ = false;
  x_.theta = pitch_rad;
  stepper_[0].phase_steps = stepper_[1].phase_steps = 0.0;
  stepper_[0].steps = stepper_[1].steps = 0;
  x_.alpha_l = x_.alpha_r = 0.0;
}

int64_t RobotPhysics::full_steps_lost(int wheel) const {
  return stepper_full_steps_lost(sc_.robot.stepper, stepper_[wheel], wheel == 0 ? x_.alpha_l : x_.alpha_r);
}

}  // namespace magnav::sim
