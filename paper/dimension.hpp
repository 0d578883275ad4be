// Dimension lines for the paper's to-scale drawings: a line between two points with an
// arrowhead at each end (when there is room), extension ticks across each end, and its text.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "render/canvas.hpp"

namespace magnav::paper {

// Vertical, at column x between two heights (pixels, y down); the text to the right of the
// line, or to its left when `text_left`.
void vertical_dimension(render::Canvas& c, double x, double y_top, double y_bottom, const std::string& text, double size,
                        render::Rgb col, bool text_left = false);
// Horizontal, at row y between two columns; the text centred below the line.
void horizontal_dimension(render::Canvas& c, double y, double x_left, double x_right, const std::string& text, double size,
                          render::Rgb col);

}  // namespace magnav::paper
