#include "render/robot_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/geometry.hpp"

namespace magnav::render {

namespace {

Rgb darker(Rgb c) {
  return {static_cast<uint8_t>(c.r * 0.55), static_cast<uint8_t>(c.g * 0.55), static_cast<uint8_t>(c.b * 0.55)};
}

// How near a point is to the viewer: the side view looks from -y, the bottom view from -z.
float nearness(Elevation v, const Eigen::Vector3f& p) { return v == Elevation::side ? -p.y() : -p.z(); }

void draw_box(Canvas& c, const ElevationFrame& f, const Eigen::Vector3f& centre, const Eigen::Vector3f& half, Rgb col,
              double alpha) {
  const cv::Point2d a = f.to_px(centre - half), b = f.to_px(centre + half);
  const cv::Rect2d r(std::min(a.x, b.x), std::min(a.y, b.y), std::abs(b.x - a.x), std::abs(b.y - a.y));
  c.rect(r, col, alpha);
  c.rect_outline(r, darker(col), 1.2);
}

}  // namespace

cv::Point2d ElevationFrame::to_px(const Eigen::Vector3f& p) const {
  const double across = view == Elevation::side ? -p.z() : p.y();
  return {axle_px.x + p.x() * px_per_mm, axle_px.y + across * px_per_mm};
}

Rgb to_rgb(const std::array<float, 3>& c) {
  auto u8 = [](float v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255)); };
  return {u8(c[0]), u8(c[1]), u8(c[2])};
}

void draw_robot_elevation(Canvas& c, const RobotShape& m, const ElevationFrame& f, double wheel_alpha) {
  const Rgb tyre{40, 40, 42};
  const float r = static_cast<float>(m.wheel_radius_mm), hw = static_cast<float>(m.wheel_half_width_mm);
  auto wheel = [&](int side, double alpha) {
    const float y = static_cast<float>(m.wheel_y_mm[side]);
    if (f.view == Elevation::bottom) {
      draw_box(c, f, {0, y, 0}, {r, hw, r}, tyre, alpha);
      return;
    }
    std::vector<cv::Point2d> rim;
    for (int i = 0; i < 64; ++i) {
      const double a = 2 * kPi * i / 64;
      rim.push_back(f.to_px({static_cast<float>(r * std::cos(a)), y, static_cast<float>(r * std::sin(a))}));
    }
    c.fill_polygon(rim, tyre, alpha);
    rim.push_back(rim.front());
    c.polyline(rim, darker(tyre), 1.5);
  };
  // In the side view the left wheel is the far one, behind everything (both drawn with
  // `wheel_alpha`, so that what lies between them shows); from below both
  // wheels reach lowest, in front of everything.
  std::vector<const RobotPart*> order;
  for (const RobotPart& p : m.parts) order.push_back(&p);
  std::stable_sort(order.begin(), order.end(), [&](const RobotPart* a, const RobotPart* b) {
    return nearness(f.view, a->centre_mm) < nearness(f.view, b->centre_mm);
  });
  if (f.view == Elevation::side) wheel(0, wheel_alpha);
  for (const RobotPart* p : order) draw_box(c, f, p->centre_mm, p->half_mm, to_rgb(p->colour), 1.0);
  if (f.view == Elevation::side)
    wheel(1, wheel_alpha);
  else
    for (int side = 0; side < 2; ++side) wheel(side, wheel_alpha);
  // The axle's centre.
  const cv::Point2d a = f.to_px({0, 0, 0});
  c.polyline({{a.x - 6, a.y}, {a.x + 6, a.y}}, {240, 240, 240}, 1.5);
  c.polyline({{a.x, a.y - 6}, {a.x, a.y + 6}}, {240, 240, 240}, 1.5);
}

}  // namespace magnav::render
