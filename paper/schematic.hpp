// The marks of the paper's schematic drawings (Figs. 1-4, 7): dimension lines (a line
// between two points with an arrowhead at each end when there is room, extension ticks
// across each end, and its text), arrows and circular arcs; and the drawing vocabulary
// those figures share.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "render/canvas.hpp"
#include "render/plot.hpp"

namespace magnav::paper {

using render::Align;
using render::Canvas;
using render::Rgb;
namespace palette = render::palette;

// An arrow from `from` to `to`, its head `size` px long.
void arrow(Canvas& c, cv::Point2d from, cv::Point2d to, Rgb col, double size);
// Points on a circle about `centre` (pixels, y down), angles counter-clockwise as seen.
std::vector<cv::Point2d> circle_points(cv::Point2d centre, double r, double a0_rad, double a1_rad, int n);

// Vertical, at column x between two heights (pixels, y down); the text to the right of the
// line, or to its left when `text_left`.
void vertical_dimension(render::Canvas& c, double x, double y_top, double y_bottom, const std::string& text,
                        double size, render::Rgb col, bool text_left = false);
// Horizontal, at row y between two columns; the text centred below the line.
void horizontal_dimension(render::Canvas& c, double y, double x_left, double x_right, const std::string& text,
                          double size, render::Rgb col);

}  // namespace magnav::paper
