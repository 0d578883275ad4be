#include "paper/schematic.hpp"

#include <algorithm>
#include <cmath>

namespace magnav::paper {

namespace {

// The line from a to b with its arrowheads and a tick across each end.
void dimension_line(render::Canvas& c, cv::Point2d a, cv::Point2d b, double size, render::Rgb col) {
  const double head = size * 0.35;
  c.polyline({a, b}, col, std::max(1.5, size * 0.08));
  const cv::Point2d d = b - a;
  const double len = std::hypot(d.x, d.y);
  const cv::Point2d u = d / len, n{-u.y, u.x};
  if (len > 2.2 * head) {
    c.fill_polygon({a, a + u * head + n * head * 0.6, a + u * head - n * head * 0.6}, col);
    c.fill_polygon({b, b - u * head + n * head * 0.6, b - u * head - n * head * 0.6}, col);
  }
  for (const cv::Point2d& p : {a, b}) c.polyline({p - n * head * 1.2, p + n * head * 1.2}, col, 1.2);
}

}  // namespace

void arrow(Canvas& c, cv::Point2d from, cv::Point2d to, Rgb col, double size) {
  c.polyline({from, to}, col, std::max(2.0, size * 0.1));
  const cv::Point2d d = (to - from) / std::max(1e-9, std::hypot(to.x - from.x, to.y - from.y)), n{-d.y, d.x};
  const double h = size * 0.5;
  c.fill_polygon({to, to - d * h + n * h * 0.45, to - d * h - n * h * 0.45}, col);
}

std::vector<cv::Point2d> circle_points(cv::Point2d centre, double r, double a0, double a1, int n) {
  std::vector<cv::Point2d> p;
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    p.push_back({centre.x + r * std::cos(a), centre.y - r * std::sin(a)});
  }
  return p;
}

void vertical_dimension(render::Canvas& c, double x, double y_top, double y_bottom, const std::string& text,
                        double size, render::Rgb col, bool text_left) {
  dimension_line(c, {x, y_top}, {x, y_bottom}, size, col);
  const double a = size * 0.35;
  c.text({text_left ? x - a * 1.8 : x + a * 1.8, 0.5 * (y_top + y_bottom) + size * 0.35}, text, size, col,
         text_left ? render::Align::right : render::Align::left);
}

void horizontal_dimension(render::Canvas& c, double y, double x_left, double x_right, const std::string& text,
                          double size, render::Rgb col) {
  dimension_line(c, {x_left, y}, {x_right, y}, size, col);
  c.text({0.5 * (x_left + x_right), y + size * 1.25}, text, size, col, render::Align::center);
}

}  // namespace magnav::paper
