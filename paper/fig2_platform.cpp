#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "core/format.hpp"
#include "paper/paper_figures.hpp"
#include "paper/schematic.hpp"
#include "render/plot.hpp"
#include "render/robot_drawing.hpp"
#include "render/scene.hpp"

namespace magnav::paper {

namespace {

// What each view names: the 3-D view from above and ahead sees the decks and the boards;
// the bottom view the drive, the IMU and the sensor arrays (the paper's caption).
const std::vector<std::string> kLabelledFromAbove = {
    "12 V 5000 mAh battery", "upper deck",      "lower deck",      "PCB", "ESP32", "LM2596 buck converter",
    "A4988 drivers",         "NEMA 17 stepper", "SS49E Hall array"};
const std::vector<std::string> kLabelledFromBelow = {"NEMA 17 stepper", "MPU6050 IMU", "SS49E Hall array",
                                                     "TCRT5000 IR modules", "lower deck"};

// The point of a part the leader ends at: toward the viewer from its centre, on the side
// it is seen from, so that it lies on a visible face rather than inside the box.
Eigen::Vector3f anchor_toward(const render::RobotPart& p, const Eigen::Vector3f& viewer_body) {
  Eigen::Vector3f a = p.centre_mm;
  for (int i = 0; i < 3; ++i) a[i] += 0.6f * p.half_mm[i] * (viewer_body[i] > p.centre_mm[i] ? 1.0f : -1.0f);
  return a;
}

// Of the parts with `label`, the one nearest the viewer.
const render::RobotPart* nearest(const render::RobotShape& m, const std::string& label,
                                 const Eigen::Vector3f& viewer_body) {
  const render::RobotPart* best = nullptr;
  for (const render::RobotPart& p : m.parts) {
    if (p.label != label) continue;
    if (!best || (p.centre_mm - viewer_body).norm() < (best->centre_mm - viewer_body).norm()) best = &p;
  }
  return best;
}

}  // namespace

Fig2View render_fig2_view(render::OffscreenGl& gl, const render::RobotLook& look, const Track& track) {
  // The robot upright on the first straight, its leading end along the line.
  const Pose2 at = track_pose_at(track, std::min(300.0, track.length_mm / 2));
  render::RobotPose pose;
  pose.x_mm = at.position.x_mm, pose.y_mm = at.position.y_mm, pose.heading_rad = at.heading_rad;
  // From ahead and to the left, above: the leading end, the decks and their boards.
  const Eigen::Vector3f eye_body{430, 490, 350};
  const Eigen::Affine3f axle = render::axle_to_world(pose, look);
  // Aimed to the robot's right so that it stands in the left of the frame, its labels on the right.
  const Eigen::Vector3f aim =
      Eigen::Vector3f{5, 0, 35} + 95.0f * Eigen::Vector3f{-eye_body.y(), eye_body.x(), 0}.normalized();
  const render::Camera cam = render::perspective_camera(axle * eye_body, axle * aim, 36.0, gl.width(), gl.height());
  render::SceneRenderer scene(gl, track, look.magnetic);
  Fig2View v;
  v.image = scene.render(cam, pose, look, {});
  const render::RobotShape model = render::robot_shape(look);
  const Eigen::Affine3f chassis = render::chassis_to_world(pose, look);
  for (const std::string& label : kLabelledFromAbove) {
    const render::RobotPart* p = nearest(model, label, eye_body);
    if (!p) continue;
    const cv::Point2f px = cam.project(chassis * anchor_toward(*p, eye_body), gl.width(), gl.height());
    v.labels.push_back({{px.x, px.y}, label});
  }
  return v;
}

void draw_fig2_platform(Canvas& c, const render::RobotLook& look, const Fig2View& view) {
  const render::PlotStyle st = render::PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px, small = st.small_px, label = st.small_px * 0.85;
  c.text({m * 0.5, m * 1.3}, "Physical arrangement of the platform, built from the scenario's geometry", st.font_px,
         palette::black, Align::left, false, true);
  const double top = m * 2.7;
  const double label_w = c.text_width("LM2596 buck converter", label) + m * 0.8;

  // (a) the render, its labels in a column over the floor right of the robot.
  const double a_w = W * 0.57;
  const double img_w = std::min(a_w - m * 0.5, (H - top - m * 0.6) * view.image.cols / view.image.rows);
  const double img_h = img_w * view.image.rows / view.image.cols;
  const cv::Rect2d img{m * 0.5, top + m * 0.4, img_w, img_h};
  c.text({m * 0.5, top}, "(a) the robot, lit and shadowed (parts to scale)", small, palette::black, Align::left, false,
         true);
  c.image(img, view.image);
  std::vector<PartLabel> a_labels;
  const double k = img_w / view.image.cols;
  for (const PartLabel& l : view.labels)
    a_labels.push_back({{img.x + l.anchor_px.x * k, img.y + l.anchor_px.y * k}, l.text});
  const double column = img.x + img.width - label_w;
  draw_part_labels(c, a_labels, {column, column, -1e9, img.y + label * 1.6, img.y + img.height - label * 0.6, label});

  // (b) the bottom view to scale, the leading end to the right, its labels on the right.
  const render::RobotShape model = render::robot_shape(look);
  const double b_x0 = a_w + m * 0.8, b_w = W - b_x0 - m * 0.3;
  c.text({b_x0, top}, "(b) bottom view (to scale)", small, palette::black, Align::left, false, true);
  const double half_len = look.lookahead_mm + 12, half_wid = look.track_width_mm / 2 + model.wheel_half_width_mm;
  const double draw_w = b_w - label_w - m * 1.2, draw_h = H - top - m * 5.5;
  const double s = std::min(draw_w / (2 * half_len), draw_h / (2 * half_wid));
  const render::ElevationFrame f{render::Elevation::bottom, {b_x0 + half_len * s, top + m * 1.4 + half_wid * s}, s};
  render::draw_robot_elevation(c, model, f);
  std::vector<PartLabel> b_labels;
  const Eigen::Vector3f below{0, 0, -1000};
  for (const std::string& name : kLabelledFromBelow) {
    const render::RobotPart* p = nullptr;
    for (const render::RobotPart& q : model.parts)
      if (q.label == name && (!p || q.centre_mm.y() < p->centre_mm.y())) p = &q;  // the one up the page
    if (p) b_labels.push_back({f.to_px(anchor_toward(*p, below)), name});
  }
  b_labels.push_back(
      {f.to_px({0, static_cast<float>(model.wheel_y_mm[1]), 0}), format("wheel, %.0f mm", 2 * look.wheel_radius_mm)});
  const double right = f.axle_px.x + half_len * s + m * 1.0;
  draw_part_labels(c, b_labels,
                   {right, right, -1e9, f.axle_px.y - half_wid * s + label, f.axle_px.y + half_wid * s, label});
  // The leading end, and the look-ahead the simulator uses.
  const double y_dim = f.axle_px.y + half_wid * s + m * 1.0;
  const cv::Point2d axle = f.to_px({0, 0, 0}), lead = f.to_px({static_cast<float>(look.lookahead_mm), 0, 0});
  horizontal_dimension(c, y_dim, std::min(axle.x, lead.x), std::max(axle.x, lead.x),
                       format("look-ahead %.0f mm", look.lookahead_mm), label, palette::blue);
  c.text({b_x0, y_dim + m * 2.6},
         look.magnetic ? "travel to the right: the Hall array leads (magnetic runs)"
                       : "travel to the right: the IR modules lead (IR runs)",
         label * 0.9, palette::grey, Align::left);
}

}  // namespace magnav::paper
