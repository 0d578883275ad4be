#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/format.hpp"
#include "paper/paper_figures.hpp"
#include "paper/schematic.hpp"
#include "render/plot.hpp"
#include "render/robot_drawing.hpp"

namespace magnav::paper {

namespace {

// The free-body diagram's tilt: a picture of the state variable, not a state of a run.
constexpr double kDrawnThetaDeg = 18;

std::vector<cv::Point2d> circle(cv::Point2d c, double r, double a0 = 0, double a1 = 2 * kPi, int n = 72) {
  return circle_points(c, r, a0, a1, n);
}

// The centre-of-mass symbol: a circle quartered black and white.
void com_marker(Canvas& c, cv::Point2d p, double r) {
  c.fill_polygon(circle(p, r), {255, 255, 255});
  for (int q : {0, 2}) {
    std::vector<cv::Point2d> pie = circle(p, r, q * kPi / 2, (q + 1) * kPi / 2, 12);
    pie.push_back(p);
    c.fill_polygon(pie, palette::black);
  }
  c.polyline(circle(p, r), palette::black, 1.5);
}

void floor_band(Canvas& c, double x0, double x1, double y, double size) {
  c.rect({x0, y, x1 - x0, size * 0.5}, {215, 212, 205});
  c.polyline({{x0, y}, {x1, y}}, palette::black, 2.0);
  for (double x = x0 + size * 0.5; x < x1; x += size * 0.8)
    c.polyline({{x, y + size * 0.5}, {x + size * 0.45, y}}, palette::grey, 1.0);
}

// (a) the side view to scale, its dimensions chained up the left (r, then l), the height
// on the right and the look-ahead below.
void side_view(Canvas& c, const Fig3Data& d, const cv::Rect2d& area, double size) {
  const render::RobotShape m = render::robot_shape(d.look);
  const double r = d.look.wheel_radius_mm, half_len = d.look.lookahead_mm + 12;
  const double left_text = c.text_width(format("l = %.0f mm", m.com_height_mm), size) + 3 * size;
  const double right_text = c.text_width(format("%.0f mm", r + m.top_mm), size) + 3 * size;
  const double s =
      std::min((area.width - left_text - right_text) / (2 * half_len), (area.height - 3.5 * size) / (r + m.top_mm));
  const double floor_y = area.y + area.height - 2.5 * size;
  const render::ElevationFrame f{render::Elevation::side, {area.x + left_text + half_len * s, floor_y - r * s}, s};
  floor_band(c, f.axle_px.x - half_len * s - 2 * size, f.axle_px.x + half_len * s + 2 * size, floor_y, size);
  render::draw_robot_elevation(c, m, f, 0.3);
  const cv::Point2d com = f.to_px({0, 0, static_cast<float>(m.com_height_mm)});
  com_marker(c, com, size * 0.45);

  const double x_left = f.axle_px.x - half_len * s - 1.5 * size;
  for (double y : {f.axle_px.y, com.y})
    c.polyline({{x_left - size * 0.4, y}, {f.axle_px.x, y}}, palette::grey, 1.0, true);
  vertical_dimension(c, x_left, f.axle_px.y, floor_y, format("r = %.0f mm", r), size, palette::black, true);
  vertical_dimension(c, x_left, com.y, f.axle_px.y, format("l = %.0f mm", m.com_height_mm), size, palette::blue, true);
  const double top_y = f.to_px({0, 0, static_cast<float>(m.top_mm)}).y;
  const double x_right = f.axle_px.x + half_len * s + 1.5 * size;
  c.polyline({{f.axle_px.x, top_y}, {x_right + size * 0.4, top_y}}, palette::grey, 1.0, true);
  vertical_dimension(c, x_right, top_y, floor_y, format("%.0f mm", r + m.top_mm), size, palette::black);
  const cv::Point2d lead = f.to_px({static_cast<float>(d.look.lookahead_mm), 0, 0});
  horizontal_dimension(c, floor_y + 1.1 * size, std::min(f.axle_px.x, lead.x), std::max(f.axle_px.x, lead.x),
                       format("look-ahead %.0f mm", d.look.lookahead_mm), size * 0.9, palette::black);
  if (!m.com_reached)
    c.text({area.x, area.y + size}, format("the parts cannot put the COM as low as %.0f mm", d.look.com_height_mm),
           size * 0.85, palette::red, Align::left);
}

// (b) the free-body diagram at the same proportions: wheel of radius r, the body's mass at
// l from the axle, tilted by theta; gravity, the wheel torque and the ground's reaction.
void free_body(Canvas& c, const Fig3Data& d, const cv::Rect2d& area, double size) {
  const double r = d.look.wheel_radius_mm, l = d.look.com_height_mm;
  const double s = std::min(area.width * 0.5 / (2 * r), (area.height - 6.5 * size) / (r + l + 25));
  const double floor_y = area.y + area.height - 3.2 * size;
  const cv::Point2d axle{area.x + area.width * 0.42, floor_y - r * s};
  const double th = kDrawnThetaDeg * kPi / 180;
  const cv::Point2d com{axle.x + l * s * std::sin(th), axle.y - l * s * std::cos(th)};
  floor_band(c, area.x, area.x + area.width, floor_y, size);

  // The wheel and the pendulum.
  c.fill_polygon(circle(axle, r * s), {235, 235, 235});
  c.polyline(circle(axle, r * s), palette::black, 2.0);
  c.polyline({axle, com}, palette::black, std::max(3.0, size * 0.16));
  com_marker(c, com, size * 0.5);
  c.fill_polygon(circle(axle, size * 0.2), palette::black);
  c.text({axle.x - size * 0.4, axle.y - size * 0.4}, "O", size * 0.9, palette::black, Align::right);

  // theta from the vertical.
  c.polyline({axle, {axle.x, com.y - size * 2.2}}, palette::grey, 1.2, true);
  c.polyline(circle(axle, l * s * 0.55, kPi / 2 - th, kPi / 2, 16), palette::blue, 2.0);
  c.text({axle.x + l * s * 0.62 * std::sin(th / 2) + size * 0.2, axle.y - l * s * 0.62 * std::cos(th / 2)}, "θ", size,
         palette::blue, Align::left);
  c.text({axle.x + 0.35 * (com.x - axle.x) - size * 0.5, axle.y + 0.35 * (com.y - axle.y)}, format("l = %.0f mm", l),
         size * 0.9, palette::blue, Align::right);
  // r, as a radius down and back.
  const cv::Point2d rim{axle.x - r * s * std::cos(0.6), axle.y + r * s * std::sin(0.6)};
  c.polyline({axle, rim}, palette::black, 1.5);
  c.text({rim.x - size * 0.3, rim.y + size * 0.2}, format("r = %.0f mm", r), size * 0.9, palette::black, Align::right);

  // Forces: the body's weight at its centre of mass, the wheel's at the axle, the torque
  // the steppers put between body and wheel, the ground's normal and friction forces.
  const double g = 3.2 * size;
  arrow(c, com, {com.x, com.y + g}, palette::red, size);
  c.text({com.x + size * 0.4, com.y + g * 0.75}, "m_b g", size * 0.9, palette::red, Align::left);
  arrow(c, axle, {axle.x, axle.y + g * 0.7}, palette::red, size * 0.8);
  c.text({axle.x + size * 0.4, axle.y + g * 0.55}, "m_w g", size * 0.8, palette::red, Align::left);
  // The motor's torque between body and wheel, drawn clear of the pendulum's lines.
  const double tr = r * s * 0.4;
  const std::vector<cv::Point2d> turn = circle(axle, tr, kPi * 0.04, kPi * 0.3, 24);
  c.polyline(turn, palette::green, 2.5);
  arrow(c, turn[turn.size() - 2], turn.back(), palette::green, size * 0.8);
  c.text({axle.x + (tr + size * 0.6) * std::cos(kPi * 0.12),
          axle.y - (tr + size * 0.6) * std::sin(kPi * 0.12) + size * 0.3},
         "τ", size, palette::green, Align::left);
  const cv::Point2d contact{axle.x, floor_y};
  arrow(c, {contact.x, contact.y + 2.6 * size}, contact, palette::purple, size);
  c.text({contact.x + size * 0.4, contact.y + 2.4 * size}, "N", size * 0.9, palette::purple, Align::left);
  arrow(c, contact, {contact.x + 2.6 * size, contact.y}, palette::purple, size);
  c.text({contact.x + 2.8 * size, contact.y - size * 0.3}, "F", size * 0.9, palette::purple, Align::left);
  // x: the axle's travel along the floor from an origin mark.
  const double x0 = area.x + size;
  const double xy = floor_y + 2.9 * size;
  c.polyline({{x0, xy - size * 0.4}, {x0, xy + size * 0.4}}, palette::black, 1.5);
  arrow(c, {x0, xy}, {contact.x - size * 0.6, xy}, palette::black, size * 0.8);
  c.text({(x0 + contact.x) / 2, xy - size * 0.35}, "x", size, palette::black, Align::center);
  // The values, from the plant the simulator integrates.
  const double vx = area.x + area.width, vy = area.y + size;
  c.text({vx, vy}, format("r = %.0f mm, l = %.0f mm", r, l), size * 0.85, palette::black, Align::right);
  c.text({vx, vy + 1.3 * size},
         format("m_b = %.2f kg (body), m_w = %.3f kg (each wheel)", d.body_mass_kg, d.wheel_mass_kg), size * 0.85,
         palette::black, Align::right);
  c.text({vx, vy + 2.6 * size}, format("θ drawn at %.0f°", kDrawnThetaDeg), size * 0.8, palette::grey, Align::right);
}

}  // namespace

Fig3Data fig3_data(const sim::Scenario& sc) {
  Fig3Data d;
  d.look = robot_look_of(sc);
  d.body_mass_kg = sc.spec.robot.plant.body_mass_kg;
  d.wheel_mass_kg = sc.spec.robot.plant.wheel_mass_kg;
  return d;
}

void draw_fig3_pendulum(Canvas& c, const Fig3Data& d) {
  const render::PlotStyle st = render::PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px, small = st.small_px;
  c.text({m * 0.5, m * 1.3}, "The platform as a wheeled inverted pendulum, from the scenario's plant", st.font_px,
         palette::black, Align::left, false, true);
  const double top = m * 2.8;
  c.text({m * 0.5, top}, "(a) side view (to scale)", small * 1.05, palette::black, Align::left, false, true);
  c.text({W * 0.55, top}, "(b) free-body diagram", small * 1.05, palette::black, Align::left, false, true);
  side_view(c, d, {m * 0.5, top + m * 0.6, W * 0.52, H - top - m * 0.8}, small);
  free_body(c, d, {W * 0.55, top + m * 0.6, W * 0.43, H - top - m * 0.8}, small);
}

}  // namespace magnav::paper
