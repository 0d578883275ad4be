// Figures of any analysed run, simulated or logged, from the analysis's own results: the
// signed error against distance along the track (the paper's Fig. 10(b) for any log), the
// path over the track coloured by |error|, and pitch over time; and, for several runs, one
// comparison figure of each kind on the same axes.
#pragma once

#include <string>
#include <vector>

#include "analysis/align.hpp"
#include "analysis/metrics.hpp"
#include "core/track.hpp"
#include "render/canvas.hpp"

namespace magnav::views {

// One run as the figures read it.
struct RunSeries {
  std::string name;
  const AlignedRun* aligned = nullptr;
  const RunMetrics* metrics = nullptr;
};

// Error against distance: regions shaded and named, the max of each region marked, the
// loss marked, both channels for one run; laps overlaid on a loop.
void draw_error_vs_distance(render::Canvas& c, const Track& track, const std::vector<RunSeries>& runs);
// The path over the track to scale: coloured by |error| with a colour bar for one run,
// one colour a run for several; start, end and loss marked; light zones and regions drawn.
// Every run needs a pose.
// `floor`: the other lines on the floor (a junction track's main line and branches the
// route left), drawn pale under the route.
void draw_overlay(render::Canvas& c, const Track& track, const std::vector<RunSeries>& runs,
                  const std::vector<const Track*>& floor = {});
// The overlay's height on a canvas `width_px` wide: its plot at the path's own aspect, so
// that a wide, flat track is not drawn in a square of white (between half and 1.25 times
// the width; beyond, the plot pads the short side).
int overlay_height_px(const Track& track, const std::vector<RunSeries>& runs, const std::vector<const Track*>& floor,
                      int width_px);
// A layout's lines for draw_overlay's floor: its main line and every branch (none when it
// has no junctions: the track is then the whole floor).
std::vector<const Track*> floor_lines(const Track& layout);
// Pitch against time, of the runs that logged it.
void draw_pitch(render::Canvas& c, const std::vector<RunSeries>& runs);

bool has_pose(const RunSeries& r);
bool has_pitch(const RunSeries& r);

}  // namespace magnav::views
