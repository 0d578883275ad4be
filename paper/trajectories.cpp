#include <algorithm>

#include "paper/paper_figures.hpp"
#include "render/plot.hpp"
#include "render/track_plot.hpp"

namespace magnav::paper {

using namespace render;

void draw_trajectories(Canvas& c, const Track& t, const std::vector<const PaperRun*>& runs,
                       const std::vector<std::string>& names) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px;
  Plot p(c, {m * 4.6, m * 1.8, W - m * 5.6, H - m * 5}, st);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const Vec2& q : track_polyline(t, 20))
    x0 = std::min(x0, q.x_mm), x1 = std::max(x1, q.x_mm), y0 = std::min(y0, q.y_mm), y1 = std::max(y1, q.y_mm);
  set_equal_aspect_limits(p, x0 - 150, x1 + 250, y0 - 150, y1 + 250);
  draw_light_zones(p, t);
  draw_track_line(p, t, {170, 170, 170}, std::max(2.0, t.line_width_mm * (p.px(1) - p.px(0))));
  const Rgb cols[] = {palette::orange, palette::blue, palette::green, palette::red};
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto* sx = runs[k]->run.telemetry.column(TelemetryColumn::sx_mm);
    const auto* sy = runs[k]->run.telemetry.column(TelemetryColumn::sy_mm);
    if (!sx || !sy) continue;
    std::vector<double> xs(sx->begin(), sx->end()), ys(sy->begin(), sy->end());
    p.line(xs, ys, cols[k % 4], names[k] + ": leading sensor path", 0.8);
  }
  p.axes("x (mm)", "y (mm)", "Paths of the leading sensor over the track");
  p.legend();
}

}  // namespace magnav::paper
