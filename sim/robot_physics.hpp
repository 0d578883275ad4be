// The physical state of one run and how it evolves (the Scenario is the model, this is
// its state): the TWIP plant, the two steppers' commanded positions and the IMU's filter,
// integrated with fixed-step RK4 in equal steps of at most 1/physics_rate_hz. While the
// robot is held, the body stays upright and still and the wheels follow their commands.
#pragma once

#include <cstdint>

#include "core/geometry.hpp"
#include "sim/floor_roughness.hpp"
#include "sim/imu_model.hpp"
#include "sim/plant.hpp"
#include "sim/scenario.hpp"
#include "sim/stepper.hpp"

namespace magnav::sim {

// Where the chassis puts a point: its footprint on the floor and its height above it.
struct MountedPoint {
  Vec2 floor;
  double height_mm;
};

class RobotPhysics {
 public:
  // Upright, held, its active sensor on the line start_s_mm along the track.
  RobotPhysics(const Scenario& sc, Rng imu_rng, Rng floor_rng);

  // Integrates to t_s (simulated seconds since the start) in equal steps that land on it.
  void advance_to(double t_s);
  // The hand lets go, the body tilted by pitch_rad; step counts and wheel angles restart.
  void release(double pitch_rad);

  double t_s() const { return t_s_; }
  bool held() const { return held_; }
  const PlantState& plant() const { return x_; }
  Vec2 axle_mm() const { return {x_.x * 1000.0, x_.y * 1000.0}; }
  // A point forward_mm ahead of the axle and lateral_mm to its left, at the sensors'
  // mounting height, for the body's current pitch.
  MountedPoint mounted(double forward_mm, double lateral_mm) const;
  StepperState& stepper(int wheel) { return stepper_[wheel]; }
  ImuModel& imu() { return imu_; }
  int64_t full_steps_lost(int wheel) const;

 private:
  void rk4_step(double dt);

  const Scenario& sc_;
  PlantState x_;
  StepperState stepper_[2];
  ImuModel imu_;
  FloorRoughness floor_;
  double t_s_ = 0.0;
  bool held_ = true;
  double axle_accel_ = 0.0;
  double theta_ddot_ = 0.0;
};

}  // namespace magnav::sim
