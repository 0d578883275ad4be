// The robot model drawn in elevation, to scale, on a canvas (vector in SVG): the side view
// (seen from its right, x to the right, z up) and the bottom view (seen from below, x to
// the right, its left side down the page). Parts are painted far to near.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "render/canvas.hpp"
#include "render/robot_shape.hpp"

namespace magnav::render {

enum class Elevation { side, bottom };

// Where the axle's centre lands on the canvas and how many pixels a millimetre is.
struct ElevationFrame {
  Elevation view = Elevation::side;
  cv::Point2d axle_px;
  double px_per_mm = 1;
  cv::Point2d to_px(const Eigen::Vector3f& body_mm) const;
};

// `wheel_alpha` < 1 lets the parts behind the near wheel show through it.
void draw_robot_elevation(Canvas& c, const RobotShape& m, const ElevationFrame& f, double wheel_alpha = 1.0);

Rgb to_rgb(const std::array<float, 3>& colour);

}  // namespace magnav::render
