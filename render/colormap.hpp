// A perceptually uniform colour map (matplotlib's viridis, from its published control
// points) for values on a scale, and the colour bar that reads it back.
#pragma once

#include <string>

#include "render/canvas.hpp"
#include "render/plot.hpp"

namespace magnav::render {

// f in [0, 1] (clamped): dark purple through blue and green to yellow.
Rgb viridis(double f);

// A vertical colour bar in `frame` for values lo..hi, ticked, with `label` beside it.
void draw_color_bar(Canvas& c, const cv::Rect2d& frame, double lo, double hi, const std::string& label,
                    const PlotStyle& st);

}  // namespace magnav::render
