#include "render/track_plot.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace magnav::render {

void set_equal_aspect_limits(Plot& p, double x0, double x1, double y0, double y1) {
  const cv::Rect2d f = p.frame();
  const double sx = (x1 - x0) / f.width, sy = (y1 - y0) / f.height, k = std::max(sx, sy);
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  p.set_limits(cx - k * f.width / 2, cx + k * f.width / 2, cy - k * f.height / 2, cy + k * f.height / 2);
}

void draw_track_line(Plot& p, const Track& t, Rgb col, double width_px) {
  std::vector<cv::Point2d> pts;
  for (const Vec2& q : track_polyline(t, 5.0)) pts.emplace_back(p.px(q.x_mm), p.py(q.y_mm));
  p.note_data_line(pts);
  p.draw_in(Layer::reference, [pts, col, width_px](Canvas& c) { c.polyline(pts, col, width_px); });
}

void draw_light_zones(Plot& p, const Track& t) {
  for (const LightZone& z : t.light_zones) {
    std::vector<cv::Point2d> disc;
    for (int i = 0; i < 72; ++i) {
      const double a = i * 2 * kPi / 72;
      disc.emplace_back(p.px(z.centre.x_mm + z.radius_mm * std::cos(a)),
                        p.py(z.centre.y_mm + z.radius_mm * std::sin(a)));
    }
    p.draw_in(Layer::shading, [disc](Canvas& c) { c.fill_polygon(disc, {255, 214, 60}, 0.35); });
  }
}

}  // namespace magnav::render
