#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/format.hpp"
#include "experiments/scoring.hpp"
#include "paper/paper_figures.hpp"
#include "render/canvas.hpp"
#include "render/offscreen_gl.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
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
  EXPECT_EQ(d.hall_clearance_mm, mag.spec.robot.geometry.mount_height_mm);
  EXPECT_EQ(d.ir_clearance_mm, ir.spec.robot.geometry.mount_height_mm);
  EXPECT_EQ(d.strip_thickness_mm, mag.strip.thickness_mm);
  EXPECT_EQ(d.air_gap_mm(), mag.spec.robot.geometry.mount_height_mm - mag.strip.thickness_mm);

  // Values of the test's own (none the paper's): the labels follow them.
  const std::string default_gap = format("%.1f mm air gap", d.air_gap_mm());
  mag.spec.robot.geometry.mount_height_mm = 9.7;
  mag.strip.thickness_mm = 1.3;
  ir.spec.robot.geometry.mount_height_mm = 11.0;
  const Fig7Data changed = fig7_data(ir, mag);
  const std::string svg = fig7_svg(changed);
  EXPECT_NE(svg.find(format("%.1f mm air gap", changed.air_gap_mm())), std::string::npos);
  EXPECT_NE(svg.find(format("%.1f mm strip", mag.strip.thickness_mm)), std::string::npos);
  EXPECT_NE(svg.find(format("%.1f mm", mag.spec.robot.geometry.mount_height_mm)), std::string::npos);
  EXPECT_NE(svg.find(format("%.1f mm", ir.spec.robot.geometry.mount_height_mm)), std::string::npos);
  EXPECT_EQ(svg.find(default_gap), std::string::npos);
}

sim::Scenario paper_scenario(const char* name) {
  return sim::load_scenario_file(test::source_path(std::string("scenarios/") + name));
}

template <class Draw>
std::string svg_of(int w, int h, Draw draw) {
  render::SvgCanvas svg(w, h, render::Font::load_default());
  draw(svg);
  return svg.str();
}

// A drawing that put ink on the page: its pixels are not all one colour.
template <class Draw>
double ink_spread(int w, int h, Draw draw) {
  render::RasterCanvas raster(w, h, render::Font::load_default());
  draw(raster);
  cv::Scalar mean, sd;
  cv::meanStdDev(raster.mat(), mean, sd);
  return sd[0] + sd[1] + sd[2];
}

// Fig. 3 draws the pendulum the simulator integrates: l is the plant's COM height and r its
// wheel radius, in both panels, and they follow the scenario.
TEST(Fig3, TheDimensionsAreThePlantsComHeightAndWheelRadius) {
  sim::Scenario sc = paper_scenario("paper-magnetic.json");
  const Fig3Data d = fig3_data(sc);
  EXPECT_EQ(d.look.com_height_mm, sc.spec.robot.plant.com_height_m * 1000);
  EXPECT_EQ(d.body_mass_kg, sc.spec.robot.plant.body_mass_kg);
  const std::string default_l = format("l = %.0f mm", d.look.com_height_mm);
  const std::string before = svg_of(2150, 1000, [&](render::Canvas& c) { draw_fig3_pendulum(c, d); });
  EXPECT_NE(before.find(default_l), std::string::npos);
  sc.spec.robot.plant.com_height_m = 0.058;  // the test's own values
  sc.spec.robot.plant.wheel_radius_m = 0.05;
  const std::string after = svg_of(2150, 1000, [&](render::Canvas& c) { draw_fig3_pendulum(c, fig3_data(sc)); });
  EXPECT_NE(after.find("l = 58 mm"), std::string::npos);
  EXPECT_NE(after.find("r = 50 mm"), std::string::npos);
  EXPECT_EQ(after.find(default_l), std::string::npos);
  EXPECT_GT(ink_spread(1075, 500, [&](render::Canvas& c) { draw_fig3_pendulum(c, d); }), 20);
}

// Fig. 4's blocks show the firmware's parameters through its table: a changed gain or rate
// in the scenario is the number drawn.
TEST(Fig4, BlocksShowTheScenariosFirmwareParameters) {
  sim::Scenario sc = paper_scenario("paper-magnetic.json");
  fw::FirmwareParams& p = sc.spec.robot.firmware;
  p.steering.kp_mm_s_per_mm = 31.5f;  // the test's own values
  p.balance.rate_hz = 333;
  p.balance.kd_mm_s2_per_dps = 17.25f;
  const std::string svg = svg_of(2150, 1150, [&](render::Canvas& c) { draw_fig4_architecture(c, p); });
  EXPECT_NE(svg.find("K_p = 31.5 (mm/s)/mm"), std::string::npos);
  EXPECT_NE(svg.find("K_d = 17.25 mm/s^2/(deg/s)"), std::string::npos);
  EXPECT_NE(svg.find("balance task, 333 Hz"), std::string::npos);
  EXPECT_GT(ink_spread(1075, 575, [&](render::Canvas& c) { draw_fig4_architecture(c, p); }), 20);
}

// Fig. 1's curves are the sensor models': at room light the IR node rises above the
// threshold over the tape only, and over a wider band for wider tape; the Hall output
// peaks over the strip's centre and does not depend on the light.
TEST(Fig1, TheCurvesAreTheSensorModelsAcrossTheLine) {
  sim::Scenario ir = paper_scenario("paper-ir.json"), mag = paper_scenario("paper-magnetic.json");
  auto band_above_threshold = [](const Fig1Data& d) {
    double lo = 1e9, hi = -1e9;
    for (std::size_t i = 0; i < d.lateral_mm.size(); ++i)
      if (d.ir_node_ambient_v[i] > d.ir_threshold_v)
        lo = std::min(lo, d.lateral_mm[i]), hi = std::max(hi, d.lateral_mm[i]);
    return hi - lo;
  };
  const Fig1Data d = fig1_data(ir, mag);
  ASSERT_FALSE(d.lateral_mm.empty());
  // Over the tape, within its width and the module's spot either side (the test's own bounds).
  EXPECT_GT(band_above_threshold(d), d.tape_width_mm / 2);
  EXPECT_LT(band_above_threshold(d), 2 * d.tape_width_mm);
  ir.track.line_width_mm = 24;  // the test's own width
  const Fig1Data wide = fig1_data(ir, mag);
  EXPECT_GT(band_above_threshold(wide), band_above_threshold(d) + 5);
  const auto peak = std::max_element(d.hall_v.begin(), d.hall_v.end()) - d.hall_v.begin();
  EXPECT_NEAR(d.lateral_mm[static_cast<std::size_t>(peak)], 0, 0.5);
  EXPECT_GT(d.hall_v[static_cast<std::size_t>(peak)], d.hall_null_v);
  mag.strip.width_mm = 21;
  const std::string svg = svg_of(2150, 1100, [&](render::Canvas& c) { draw_fig1_modalities(c, fig1_data(ir, mag)); });
  EXPECT_NE(svg.find("strip, 21 mm"), std::string::npos);
  EXPECT_NE(svg.find("tape, 24 mm"), std::string::npos);
  EXPECT_GT(ink_spread(1075, 550, [&](render::Canvas& c) { draw_fig1_modalities(c, d); }), 20);
}

// Fig. 2 renders the robot built from the scenario: every label's leader ends inside the
// render, the render is not blank, and a higher COM raises the battery in the picture.
TEST(Fig2, TheRenderIsTheScenariosRobotWithItsPartsLabelled) {
  sim::Scenario sc = paper_scenario("paper-magnetic.json");
  auto gl = render::OffscreenGl::create(480, 360, 1);
  const render::RobotLook look = robot_look_of(sc);
  const Fig2View v = render_fig2_view(*gl, look, sc.track);
  ASSERT_EQ(v.image.cols, 480);
  cv::Scalar mean, sd;
  cv::meanStdDev(v.image, mean, sd);
  EXPECT_GT(sd[0], 10);
  ASSERT_GE(v.labels.size(), 8u);
  double battery_y = 0;
  for (const PartLabel& l : v.labels) {
    EXPECT_TRUE(l.anchor_px.x > 0 && l.anchor_px.x < 480 && l.anchor_px.y > 0 && l.anchor_px.y < 360) << l.text;
    if (l.text == "12 V 5000 mAh battery") battery_y = l.anchor_px.y;
  }
  render::RobotLook taller = look;
  taller.com_height_mm = look.com_height_mm + 25;
  double taller_battery_y = 1e9;
  for (const PartLabel& l : render_fig2_view(*gl, taller, sc.track).labels) {
    if (l.text == "12 V 5000 mAh battery") taller_battery_y = l.anchor_px.y;
  }
  EXPECT_GT(battery_y, 0);
  EXPECT_LT(taller_battery_y, battery_y - 10);
  const std::string svg = svg_of(2150, 1000, [&](render::Canvas& c) { draw_fig2_platform(c, look, v); });
  EXPECT_NE(svg.find(format("look-ahead %.0f mm", look.lookahead_mm)), std::string::npos);
  EXPECT_NE(svg.find("MPU6050 IMU"), std::string::npos);
}

// A canvas that keeps every polyline drawn on it, with its colour.
class PolylineRecorder : public render::Canvas {
 public:
  PolylineRecorder(int w, int h) : Canvas(render::Font::load_default()), w_(w), h_(h) {}
  int width() const override { return w_; }
  int height() const override { return h_; }
  void image(const cv::Rect2d&, const cv::Mat&) override {}
  struct Line {
    std::vector<cv::Point2d> pts;
    render::Rgb colour;
  };
  std::vector<Line> lines;

 protected:
  void draw_text(cv::Point2d, const std::string&, double, render::Rgb, render::Align, bool, bool) override {}
  void draw_polyline(const std::vector<cv::Point2d>& pts, render::Rgb c, double, bool) override {
    lines.push_back({pts, c});
  }
  void draw_fill_polygon(const std::vector<cv::Point2d>&, render::Rgb, double) override {}

 private:
  int w_, h_;
};

// Fig. 9(b) draws the IR run up to where it lost the line and no further: after the loss
// the robot wanders and its s runs back, and a line joining those samples would be drawn
// left of the loss along a stretch it never drove. The true error's line ends at the loss.
TEST(Fig9, TheTelemetryEndsWhereTheLineWasLost) {
  PaperRun r;
  r.scenario = paper_scenario("paper-ir.json");
  r.run = sim::run_scenario(r.scenario);
  r.scored = experiments::score_run(r.run, r.scenario, "(in memory)", &r.aligned);
  const RunMetrics& m = r.scored.metrics;
  ASSERT_NE(m.status, RunStatus::completed);
  // The test's own check that the log has what the figure must leave out: samples after
  // the run's end whose s runs back from the loss.
  double least_after = INFINITY;
  for (std::size_t i = m.scored_end; i < r.aligned.s_mm.size(); ++i)
    least_after = std::min(least_after, r.aligned.s_mm[i]);
  ASSERT_LT(least_after, m.distance_mm - 20.0);

  PolylineRecorder c(2150, 1400);
  const Filmstrip frames{{cv::Mat(120, 160, CV_8UC3, cv::Scalar(200, 200, 200)), "t = 0 s, s = 0 mm"}};
  draw_run_figure(c, r, frames, true, 30.0);
  // The loss: the one vertical red line; the true error: the longest black line.
  double loss_x = NAN;
  const PolylineRecorder::Line* truth = nullptr;
  for (const auto& l : c.lines) {
    const bool red = l.colour.r > 150 && l.colour.g < 80 && l.colour.b < 80;
    if (red && l.pts.size() == 2 && std::abs(l.pts[0].x - l.pts[1].x) < 1e-9) loss_x = l.pts[0].x;
    const bool black = l.colour.r < 40 && l.colour.g < 40 && l.colour.b < 40;
    if (black && (!truth || l.pts.size() > truth->pts.size())) truth = &l;
  }
  ASSERT_TRUE(std::isfinite(loss_x));
  ASSERT_NE(truth, nullptr);
  double right_most = -INFINITY;
  for (const cv::Point2d& p : truth->pts) right_most = std::max(right_most, p.x);
  EXPECT_LE(right_most, loss_x + 1.0);
  EXPECT_NEAR(truth->pts.back().x, loss_x, 3.0) << "the line goes on after the loss, back along the track";
}

}  // namespace
}  // namespace magnav::paper
