// The robot as parts laid out from its scenario's geometry: wheels on the axle, the two
// NEMA 17s on it, the lower deck with the PCB and its boards above the motors, the upper
// deck with the battery standing on posts above that, the MPU6050 at the chassis centre,
// and the Hall array and the IR modules at opposite ends at their mount height. The battery
// is raised until the parts' centre of mass stands the scenario's COM height above the
// axle, so a robot drawn from a scenario is the pendulum that scenario simulates.
//
// Plain data, one builder: the 3-D scene meshes it, the paper's Figs. 2 and 3 draw it in
// elevation and label its parts.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace magnav::render {

struct RobotLook {
  double wheel_radius_mm = 42, track_width_mm = 190, lookahead_mm = 80, sensor_height_mm = 7;
  double com_height_mm = 45;  // the body's centre of mass above the axle
  double imu_height_mm = 20;  // the MPU6050 above the axle
  bool magnetic = true;       // which end leads: the Hall array (magnetic) or the IR modules
  // Lateral positions of the sensors (mm, + left).
  std::vector<double> hall_positions_mm = {18, 9, 0, -9, -18};
  std::vector<double> ir_positions_mm = {6.5, -6.5};
  bool operator==(const RobotLook&) const = default;
};

// A box in the body frame: x toward the leading end, y left, z up, origin on the axle (mm).
struct RobotPart {
  std::string label;  // what a figure calls it; empty for structure (posts, brackets)
  Eigen::Vector3f centre_mm = Eigen::Vector3f::Zero();
  Eigen::Vector3f half_mm = Eigen::Vector3f::Zero();
  std::array<float, 3> colour{0.5f, 0.5f, 0.5f};
  double mass_g = 0;  // approximate, only a weight for the centre of mass
};

struct RobotShape {
  std::vector<RobotPart> parts;  // the body; the wheels are apart (they turn)
  double wheel_radius_mm = 0, wheel_half_width_mm = 0;
  std::array<double, 2> wheel_y_mm{};  // left, right
  // The parts' centre of mass above the axle: the look's COM height, unless even the
  // lowest battery mount puts it higher (then com_reached is false and this says where).
  double com_height_mm = 0;
  bool com_reached = false;
  double top_mm = 0;  // the highest point above the axle
  const RobotPart* find(const std::string& label) const;
};

RobotShape robot_shape(const RobotLook& look);

}  // namespace magnav::render
