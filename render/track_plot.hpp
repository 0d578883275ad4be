// A track drawn on a plot to scale: its centreline at the line's width, its light zones
// as discs, and data limits that keep one millimetre the same on both axes.
#pragma once

#include "core/track.hpp"
#include "render/plot.hpp"

namespace magnav::render {

// Limits around [x0, x1] x [y0, y1], widened on one axis so both share a scale.
void set_equal_aspect_limits(Plot& p, double x0, double x1, double y0, double y1);
// The centreline as a polyline `width_px` wide, under the data (labels keep clear of it).
void draw_track_line(Plot& p, const Track& t, Rgb color, double width_px);
// Each light zone as a translucent yellow disc, with the shading.
void draw_light_zones(Plot& p, const Track& t);

}  // namespace magnav::render
