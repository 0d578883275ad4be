#include "sim/robot_physics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace magnav::sim {

namespace {
// sin and cos renormalised to the unit circle (one Newton step on s^2 + c^2 = 1): rotation's
// rounding would otherwise let the magnitude wander.
SinCos renormalised(const SinCos& a) {
  const double k = 1.5 - 0.5 * (a.s * a.s + a.c * a.c);
  return {a.s * k, a.c * k};
}
}  // namespace

RobotPhysics::RobotPhysics(const RobotModel& robot, const FloorParams& floor, double physics_rate_hz,
                           Pose2 sensor_start, Rng imu_rng, Rng floor_rng)
    : robot_(robot),
      physics_rate_hz_(physics_rate_hz),
      coefficients_(plant_coefficients(robot.plant)),
      angles_(robot.stepper),
      floor_(floor, floor_rng) {
  imu_.init(robot.imu, robot.plant.gravity_m_s2, imu_rng);
  const double back_mm = robot.geometry.lookahead_mm;
  const Vec2 axle = sensor_start.position - back_mm * unit_from_heading(sensor_start.heading_rad);
  x_.x_m = axle.x_mm / 1000.0;
  x_.y_m = axle.y_mm / 1000.0;
  x_.psi_rad = sensor_start.heading_rad;
  refresh_trig();
}

void RobotPhysics::command_step_rate(int wheel, double sps, double at_s) {
  if (showing_) throw std::logic_error("a motor command inside a stretch integrated past it");
  if (stepper_rate_change_pending(stepper_[wheel])) advance_to(at_s);
  stepper_command_rate(stepper_[wheel], sps, at_s, t_s_);
}

void RobotPhysics::command_drivers(bool enabled, double at_s) {
  if (stepper_[0].enabled == enabled && stepper_[1].enabled == enabled) return;
  if (showing_) throw std::logic_error("a driver command inside a stretch integrated past it");
  advance_to(at_s);
  stepper_[0].enabled = stepper_[1].enabled = enabled;
}

double RobotPhysics::electrical_lag_rad(int wheel) const {
  return stepper_electrical_lag_rad(robot_.stepper, angles_, stepper_[wheel],
                                    wheel == 0 ? x_.alpha_l_rad : x_.alpha_r_rad);
}

void RobotPhysics::stage_commands_rad(int wheel, double dt, double out[3]) const {
  const double d = angles_.rad_per_step();
  const double cell[4] = {0.0, dt / 6, 5 * dt / 6, dt};
  // The phase is linear up to the rate's change (or the step's end) and after it.
  const double switch_t = std::min(stepper_[wheel].rate_switch_s - t_s_, dt),
               p_switch = phase_after_steps(wheel, switch_t);
  double p[4];
  for (int k = 0; k < 4; ++k) p[k] = phase_after_steps(wheel, cell[k]);
  // The stages sit at the first cell's start, mid-step and the last cell's end.
  const double p_stage[3] = {p[0], phase_after_steps(wheel, dt / 2), p[3]};
  for (int k = 0; k < 3; ++k) {
    // Integrals over the cell of the staircase and of the phase, a piece each side of a
    // rate change inside it.
    const double ta = cell[k], tb = cell[k + 1];
    double stair = 0.0, ramp = 0.0;
    if (switch_t > ta && switch_t < tb) {
      stair = (switch_t - ta) * angles_.mean_angle_rad(p[k], p_switch) +
              (tb - switch_t) * angles_.mean_angle_rad(p_switch, p[k + 1]);
      ramp = 0.5 * ((switch_t - ta) * (p[k] + p_switch) + (tb - switch_t) * (p_switch + p[k + 1]));
    } else {
      stair = (tb - ta) * angles_.mean_angle_rad(p[k], p[k + 1]);
      ramp = 0.5 * (tb - ta) * (p[k] + p[k + 1]);
    }
    // The ramp at the stage's time plus the ripple's mean over the cell.
    out[k] = d * p_stage[k] + (stair - d * ramp) / (tb - ta);
  }
}

void RobotPhysics::refresh_trig() {
  theta_sc_ = sincos_of(x_.theta_rad);
  psi_sc_ = sincos_of(x_.psi_rad);
  lag_sc_[0] = sincos_of(electrical_lag_rad(0));
  lag_sc_[1] = sincos_of(electrical_lag_rad(1));
  steps_since_refresh_ = 0;
}

MountedPoint RobotPhysics::mounted(double forward_mm, double lateral_mm) const {
  const double r_mm = robot_.plant.wheel_radius_m * 1000.0;
  const double z = robot_.geometry.mount_height_mm - r_mm;  // below the axle: negative
  const SinCos& theta_sc = showing_ ? view_.theta_sc : theta_sc_;
  const SinCos& psi_sc = showing_ ? view_.psi_sc : psi_sc_;
  const double s = theta_sc.s, c = theta_sc.c;
  const double fwd = forward_mm * c + z * s;
  const Vec2 axle = axle_mm();
  const Vec2 ahead{psi_sc.c, psi_sc.s}, left{-psi_sc.s, psi_sc.c};
  MountedPoint m;
  m.floor = axle + fwd * ahead + lateral_mm * left;
  m.height_mm = r_mm - forward_mm * s + z * c;
  return m;
}

void RobotPhysics::rk4_step(double dt, double view_after_s) {
  // The floor's unevenness acts as a radius mismatch that changes over centimetres: held
  // over the step (0.7 mm of travel in 5 ms at the paper's 130 mm/s, against its 20 mm correlation
  // length), the plant's own mismatch plus the floor's.
  PlantParams pp = robot_.plant;
  pp.wheel_radius_mismatch += floor_.radius_mismatch();
  const double teeth = robot_.stepper.rotor_teeth;
  // Accelerations for the IMU as mean changes over the step: an RK stage's derivative is
  // not the motion's (with the stiff stepper spring it is biased).
  const double v0 = forward_speed_m_s(pp, x_), w0 = x_.theta_dot_rad_s;
  // The STEP pulses land inside the step, many to a step at speed. RK4 weighs its stages at
  // 0, dt/2 (twice) and dt by 1/6, 4/6 and 1/6, as Simpson's rule weighs the cells [0, dt/6],
  // [dt/6, 5dt/6] and [5dt/6, dt]: each stage sees the phase's ramp at its own time plus the
  // staircase's ripple averaged over its cell (the analytic sub-step), so that the step
  // integrates the staircase's mean exactly instead of sampling it at three instants, which
  // aliases the microstep ripple with the step. The electrical lag is rotated from the
  // step start's, whose command is the staircase's there.
  const PlantState x0 = x_;
  const double cmd0[2] = {angles_.commanded_rad(stepper_[0]), angles_.commanded_rad(stepper_[1])};
  double cmd_stage[2][3];
  stage_commands_rad(0, dt, cmd_stage[0]);
  stage_commands_rad(1, dt, cmd_stage[1]);
  const double cmd_end[2] = {commanded_after_rad(0, dt), commanded_after_rad(1, dt)};
  // Each stage's command and commanded speed (stages 1 and 2 share the middle's).
  const double d = angles_.rad_per_step();
  double cmd_rate_rad_s[2][3];
  for (int m = 0; m < 2; ++m) {
    cmd_rate_rad_s[m][0] = stepper_[m].rate_sps * d;
    cmd_rate_rad_s[m][1] = rate_after_sps(m, dt / 2) * d;
    cmd_rate_rad_s[m][2] = rate_after_sps(m, dt) * d;
  }
  constexpr int kCell[4] = {0, 1, 1, 2};
  const StepperParams& sp = robot_.stepper;
  const auto torque = [&](int m, double alpha, double alpha0, double alpha_dot, int stage) {
    const int c = kCell[stage];
    const double moved = cmd_stage[m][c] - cmd0[m] - (alpha - alpha0);
    return stepper_torque_from_sin_lag_nm(sp, stepper_[m].enabled, cmd_rate_rad_s[m][c],
                                          sincos_rotated(lag_sc_[m], teeth * moved).s, alpha_dot);
  };
  const bool view = view_after_s >= 0.0 && view_after_s <= dt;
  PlantState* const stages = view_stages_;
  x_ = plant_rk4_step(
      pp, coefficients_, x_, theta_sc_, psi_sc_, dt,
      [&](const PlantState& s, int stage, double& tl, double& tr) {
        tl = torque(0, s.alpha_l_rad, x0.alpha_l_rad, s.alpha_dot_l_rad_s, stage);
        tr = torque(1, s.alpha_r_rad, x0.alpha_r_rad, s.alpha_dot_r_rad_s, stage);
      },
      view ? stages : nullptr);
  if (view) {
    view_.t_s = t_s_ + view_after_s;
    view_.x = plant_rk4_dense(x0, stages, dt, view_after_s / dt);
    view_.theta_sc = sincos_of(view_.x.theta_rad);
    view_.psi_sc = sincos_of(view_.x.psi_rad);
    view_.lag_rad[0] = teeth * (commanded_after_rad(0, view_after_s) - view_.x.alpha_l_rad);
    view_.lag_rad[1] = teeth * (commanded_after_rad(1, view_after_s) - view_.x.alpha_r_rad);
  }
  theta_ddot_ = (x_.theta_dot_rad_s - w0) / dt;
  axle_accel_ = (forward_speed_m_s(pp, x_) - v0) / dt;
  // Carry the trig to the step's end; the lag's with the command at the step's end (the
  // pulses stepper_advance is about to issue).
  theta_sc_ = renormalised(sincos_rotated(theta_sc_, x_.theta_rad - x0.theta_rad));
  psi_sc_ = renormalised(sincos_rotated(psi_sc_, x_.psi_rad - x0.psi_rad));
  const double alpha_moved[2] = {x_.alpha_l_rad - x0.alpha_l_rad, x_.alpha_r_rad - x0.alpha_r_rad};
  for (int m = 0; m < 2; ++m) {
    const double moved = cmd_end[m] - cmd0[m] - alpha_moved[m];
    lag_sc_[m] = renormalised(sincos_rotated(lag_sc_[m], teeth * moved));
  }
  // What each wheel rolled (its angle over the floor: relative to the body plus the pitch).
  const double r_mm = pp.wheel_radius_m * 1000.0, pitched = x_.theta_rad - x0.theta_rad;
  floor_.roll((alpha_moved[0] + pitched) * r_mm, (alpha_moved[1] + pitched) * r_mm);
}

void RobotPhysics::advance_showing(double t_view_s, double t_end_s) {
  if (held_ || t_end_s <= t_view_s || t_view_s <= t_s_) {
    advance_to(t_view_s);  // held still, or nothing to gain
    return;
  }
  view_at_s_ = t_view_s;
  advance_to(t_end_s);
  view_at_s_ = -1.0;
  showing_ = true;
}

void RobotPhysics::advance_to(double t_target) {
  if (showing_) {
    if (t_target < t_s_ - 1e-12) throw std::logic_error("a capture inside a stretch already integrated past it");
    showing_ = false;
  }
  const double h = 1.0 / physics_rate_hz_;
  // Equal steps that land on the target (no sliver steps before events), of at most h or
  // up to 1 % over it: the balance job's start jitters by microseconds, and a period a
  // little longer than h is one step, not two of half its length.
  const double gap = t_target - t_s_;
  if (gap <= 1e-12) return;
  constexpr double kStretch = 1.01;
  const int n = std::max(1, static_cast<int>(std::ceil(gap / (h * kStretch) - 1e-9)));
  const double dt = gap / n;
  for (int k = 0; k < n; ++k) {
    if (!held_) rk4_step(dt, view_at_s_ >= 0.0 ? view_at_s_ - t_s_ : -1.0);
    stepper_advance(stepper_[0], t_s_, dt);
    stepper_advance(stepper_[1], t_s_, dt);
    if (held_) {
      // Held upright by hand: the body does not move; the wheels follow their commands.
      x_.alpha_l_rad = angles_.commanded_rad(stepper_[0]);
      x_.alpha_r_rad = angles_.commanded_rad(stepper_[1]);
      axle_accel_ = theta_ddot_ = 0.0;
    } else if (++steps_since_refresh_ >= kTrigRefreshSteps) {
      refresh_trig();
    }
    t_s_ += dt;
    imu_.update({x_.theta_rad, x_.theta_dot_rad_s, theta_ddot_, axle_accel_, stepper_[0].enabled, theta_sc_}, dt);
  }
  t_s_ = t_target;
}

void RobotPhysics::release(double pitch_rad) {
  held_ = false;
  x_.theta_rad = pitch_rad;
  stepper_[0].phase_steps = stepper_[1].phase_steps = 0.0;
  stepper_[0].steps = stepper_[1].steps = 0;
  x_.alpha_l_rad = x_.alpha_r_rad = 0.0;
  refresh_trig();
}

int64_t RobotPhysics::full_steps_lost(int wheel) const {
  return stepper_full_steps_of_lag(showing_ ? view_.lag_rad[wheel] : electrical_lag_rad(wheel));
}

}  // namespace magnav::sim
