#include <gtest/gtest.h>

#include "render/robot_shape.hpp"

namespace magnav::render {
namespace {

double bottom(const RobotPart& p) { return p.centre_mm.z() - p.half_mm.z(); }

// Whether two boxes share volume (touching faces do not count).
bool interiors_meet(const RobotPart& a, const RobotPart& b) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(a.centre_mm[i] - b.centre_mm[i]) >= a.half_mm[i] + b.half_mm[i] - 1e-3f) return false;
  }
  return true;
}

void expect_no_part_inside_another(const RobotShape& m) {
  for (std::size_t i = 0; i < m.parts.size(); ++i)
    for (std::size_t j = i + 1; j < m.parts.size(); ++j)
      EXPECT_FALSE(interiors_meet(m.parts[i], m.parts[j]))
          << "'" << m.parts[i].label << "' #" << i << " and '" << m.parts[j].label << "' #" << j;
}

// The robot drawn is the pendulum simulated: its parts' centre of mass stands the look's
// COM height above the axle, for the default look and for a taller one.
TEST(RobotShape, TheCentreOfMassIsTheLooksComHeight) {
  RobotLook look;
  RobotShape m = robot_shape(look);
  EXPECT_TRUE(m.com_reached);
  EXPECT_NEAR(m.com_height_mm, look.com_height_mm, 0.01);
  const double battery_z = m.find("12 V 5000 mAh battery")->centre_mm.z();

  look.com_height_mm = 63;  // the test's own value
  m = robot_shape(look);
  EXPECT_TRUE(m.com_reached);
  EXPECT_NEAR(m.com_height_mm, 63, 0.01);
  EXPECT_GT(m.find("12 V 5000 mAh battery")->centre_mm.z(), battery_z + 10);
  EXPECT_GT(m.top_mm, m.find("12 V 5000 mAh battery")->centre_mm.z());
}

// A COM lower than the parts allow is not faked: the model says it was not reached and
// where its centre of mass is.
TEST(RobotShape, AComBelowWhatThePartsAllowIsReportedNotReached) {
  RobotLook look;
  look.com_height_mm = 4;
  const RobotShape m = robot_shape(look);
  EXPECT_FALSE(m.com_reached);
  EXPECT_GT(m.com_height_mm, 4 + 5);
}

// The sensors' faces sit at the mount height above the floor (the axle is a wheel radius
// up), the array in use at the leading (+x) end, the other at the far end, the wheels at
// half the track width.
TEST(RobotShape, SensorsSitAtTheirMountHeightWithTheActiveArrayLeading) {
  for (bool magnetic : {true, false}) {
    RobotLook look;
    look.magnetic = magnetic;
    look.sensor_height_mm = 9.5;
    look.wheel_radius_mm = 50;
    look.lookahead_mm = 95;
    const RobotShape m = robot_shape(look);
    int hall = 0, ir = 0;
    for (const RobotPart& p : m.parts) {
      const bool is_hall = p.label == "SS49E Hall array", is_ir = p.label == "TCRT5000 IR modules";
      if (!is_hall && !is_ir) continue;
      EXPECT_NEAR(bottom(p) + look.wheel_radius_mm, 9.5, 1e-4);
      const double leading_sign = (is_hall == magnetic) ? 1 : -1;
      EXPECT_NEAR(p.centre_mm.x(), leading_sign * 95, 1e-4);
      (is_hall ? hall : ir)++;
    }
    EXPECT_EQ(hall, static_cast<int>(look.hall_positions_mm.size()));
    EXPECT_EQ(ir, static_cast<int>(look.ir_positions_mm.size()));
    EXPECT_EQ(m.wheel_y_mm[0], look.track_width_mm / 2);
    EXPECT_EQ(m.wheel_y_mm[1], -look.track_width_mm / 2);
    EXPECT_EQ(m.wheel_radius_mm, 50);
  }
}

// Parts are laid out, not piled: no two share volume, for the paper's robot and a smaller one.
TEST(RobotShape, NoPartIsInsideAnother) {
  RobotLook look;
  expect_no_part_inside_another(robot_shape(look));
  look.track_width_mm = 160;
  look.lookahead_mm = 62;
  look.com_height_mm = 70;
  look.magnetic = false;
  expect_no_part_inside_another(robot_shape(look));
}

}  // namespace
}  // namespace magnav::render
