// The physical state of one run and how it evolves (the Scenario is the model, this is
// its state): the TWIP plant, the two steppers' commanded positions and the IMU's filter,
// integrated with fixed-step RK4 in equal steps of at most 1/physics_rate_hz. While the
// robot is held, the body stays upright and still and the wheels follow their commands.
//
// The firmware's motor commands arrive at its ticks, between the IMU captures the
// integrator lands on: a STEP-rate change is resolved inside the step that contains it
// (the commanded phase is piecewise linear in time, known in closed form), and a
// navigation capture once the step's commands are all in reads the state inside the step
// from RK4's continuous extension (advance_showing), so a step is a whole balance period.
// The pulses inside a step reach the stages as the staircase's mean over each stage's share
// of the step (the analytic sub-step, see rk4_step), so that a step as long as a balance
// period (5 ms, a dozen pulses at cruise) integrates the staircase as a fine one does.
//
// Cheaper, with the same physics: the sines and cosines of pitch, heading and both motors'
// electrical lag are carried from step to step by rotation (sincos_step.hpp) instead of
// calling libm at each, refreshed exactly every kTrigRefreshSteps; the plant's mass terms
// and the microstep table are computed once.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/geometry.hpp"
#include "sim/floor_roughness.hpp"
#include "sim/imu_model.hpp"
#include "sim/plant.hpp"
#include "sim/scenario.hpp"
#include "sim/sincos_step.hpp"
#include "sim/stepper.hpp"

namespace magnav::sim {

// Where the chassis puts a point: its footprint on the floor and its height above it.
struct MountedPoint {
  Vec2 floor;
  double height_mm;
};

class RobotPhysics {
 public:
  // Upright, held, its active sensor (robot.geometry.lookahead_mm ahead of the axle) at
  // `sensor_start`, on `floor`; integrated at physics_rate_hz's step or shorter.
  RobotPhysics(const RobotModel& robot, const FloorParams& floor, double physics_rate_hz, Pose2 sensor_start,
               Rng imu_rng, Rng floor_rng);

  // Integrates to t_s (simulated seconds since the start) in equal steps that land on it.
  void advance_to(double t_s);
  // A capture at t_view_s inside the stretch to t_end_s whose motor commands are all in (no
  // firmware tick before t_end_s): integrates to t_end_s without a break at the capture and
  // shows, until advance_to(t_end_s), the state at t_view_s from the step's continuous
  // extension (plant_rk4_dense). A break there would cost a whole RK4 step.
  void advance_showing(double t_view_s, double t_end_s);
  // The hand lets go, the body tilted by pitch_rad; step counts and wheel angles restart.
  void release(double pitch_rad);

  // The shown state: at the last capture (advance_showing), else where the integration is.
  double t_s() const { return showing_ ? view_.t_s : t_s_; }
  bool held() const { return held_; }
  const PlantState& plant() const { return showing_ ? view_.x : x_; }
  Vec2 axle_mm() const { return {plant().x_m * 1000.0, plant().y_m * 1000.0}; }
  // A point forward_mm ahead of the axle and lateral_mm to its left, at the sensors'
  // mounting height, for the body's current pitch.
  MountedPoint mounted(double forward_mm, double lateral_mm) const;
  const StepperState& stepper(int wheel) const { return stepper_[wheel]; }
  // The firmware sets a motor's STEP rate at at_s (>= t_s()): it takes effect inside the
  // next step. A second command before the first has taken effect integrates up to it.
  void command_step_rate(int wheel, double sps, double at_s);
  // Drivers on or off at at_s: the torque model changes, so the integration lands there.
  void command_drivers(bool enabled, double at_s);
  ImuModel& imu() { return imu_; }
  int64_t full_steps_lost(int wheel) const;

 private:
  // Rotation carries rounding (~1e-16 a step); an exact refresh this often bounds the drift
  // of the carried angles far below anything physical (1e-13 rad).
  static constexpr int kTrigRefreshSteps = 1000;

  // One step; where view_after_s lies in [0, dt], the state that far in becomes the view.
  void rk4_step(double dt, double view_after_s = -1.0);
  // Commanded position and rate of a motor t seconds into the step that starts now.
  double phase_after_steps(int wheel, double t) const { return stepper_phase_after_steps(stepper_[wheel], t_s_, t); }
  double rate_after_sps(int wheel, double t) const { return stepper_rate_after_sps(stepper_[wheel], t_s_, t); }
  double commanded_after_rad(int wheel, double t) const {
    return angles_.angle_rad(static_cast<int64_t>(std::floor(phase_after_steps(wheel, t))));
  }
  // The commands the RK stages at 0, dt/2 and dt of the step about to be taken see (see
  // rk4_step): the phase's ramp at the stage's time plus the staircase's ripple averaged
  // over the stage's share of the step.
  void stage_commands_rad(int wheel, double dt, double out[3]) const;
  void refresh_trig();
  double electrical_lag_rad(int wheel) const;

  const RobotModel& robot_;
  const double physics_rate_hz_;
  const PlantCoefficients coefficients_;
  const StepperAngleTable angles_;
  PlantState x_;
  SinCos theta_sc_, psi_sc_, lag_sc_[2];  // of x_.theta, x_.psi, each motor's electrical lag
  int steps_since_refresh_ = 0;
  StepperState stepper_[2];
  ImuModel imu_;
  FloorRoughness floor_;
  double t_s_ = 0.0;
  bool held_ = true;
  // What advance_showing shows: the state at a capture inside the last stretch integrated.
  struct View {
    double t_s = 0.0;
    PlantState x;
    SinCos theta_sc, psi_sc;
    double lag_rad[2] = {0.0, 0.0};  // each motor's electrical lag then
  };
  View view_;
  PlantState view_stages_[4];  // a step's stage derivatives, when a view falls inside it (rk4_step's scratch)
  bool showing_ = false;
  double view_at_s_ = -1.0;  // while advance_showing integrates: the time to show (absolute)
  double axle_accel_ = 0.0;
  double theta_ddot_ = 0.0;
};

}  // namespace magnav::sim
