#include <string>

#include <gtest/gtest.h>

#include "core/format.hpp"
#include "paper/paper_figures.hpp"
#include "render/canvas.hpp"
#include "sim/scenario.hpp"
#include "tests/support/test_support.hpp"

namespace magnav::paper {
namespace {

std::string fig7_svg(const Fig7Data& d) {
  render::SvgCanvas svg(2150, 640, render::Font::load_default());
  draw_fig7_mounting(svg, d);
  return svg.str();
}

// Fig. 7 is drawn from the scenarios: its dimensions are the robots' mount heights and the
// strip's thickness as the scenario files give them, and follow a change to either.
TEST(Fig7, TheDimensionsDrawnAreTheScenariosMountHeightsAndStripThickness) {
  sim::Scenario ir = sim::load_scenario_file(test::source_path("scenarios/paper-ir.json"));
  sim::Scenario mag = sim::load_scenario_file(test::source_path("scenarios/paper-magnetic.json"));
  const Fig7Data d = fig7_data(ir, mag);
  EXPECT_EQ(d.hall_clearance_mm, mag.robot.geometry.mount_height_mm);
  EXPECT_EQ(d.ir_clearance_mm, ir.robot.geometry.mount_height_mm);
  EXPECT_EQ(d.strip_thickness_mm, mag.environment.strip.thickness_mm);
  EXPECT_EQ(d.air_gap_mm(), mag.robot.geometry.mount_height_mm - mag.environment.strip.thickness_mm);

  // Values of the test's own (none the paper's): the labels follow them.
  const std::string default_gap = format("%.1f mm air gap", d.air_gap_mm());
  mag.robot.geometry.mount_height_mm = 9.7;
  mag.environment.strip.thickness_mm = 1.3;
  ir.robot.geometry.mount_height_mm = 11.0;
  const Fig7Data changed = fig7_data(ir, mag);
  const std::string svg = fig7_svg(changed);
  EXPECT_NE(svg.find(format("%.1f mm air gap", changed.air_gap_mm())), std::string::npos);
  EXPECT_NE(svg.find(format("%.1f mm strip", mag.environment.strip.thickness_mm)), std::string::npos);
  EXPECT_NE(svg.find(format("%.1f mm", mag.robot.geometry.mount_height_mm)), std::string::npos);
  EXPECT_NE(svg.find(format("%.1f mm", ir.robot.geometry.mount_height_mm)), std::string::npos);
  EXPECT_EQ(svg.find(default_gap), std::string::npos);
}

}  // namespace
}  // namespace magnav::paper
