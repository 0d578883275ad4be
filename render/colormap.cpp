#include "render/colormap.hpp"

#include <algorithm>
#include <cmath>

namespace magnav::render {

Rgb viridis(double f) {
  // viridis at 0, 1/8, ..., 1 (matplotlib's _viridis_data, sampled).
  static constexpr Rgb kStops[] = {{68, 1, 84},    {71, 44, 122}, {59, 81, 139},  {44, 113, 142}, {33, 144, 141},
                                   {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}};
  f = std::clamp(std::isfinite(f) ? f : 0.0, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(f));
  const double t = f - i;
  const auto mix = [t](uint8_t a, uint8_t b) { return static_cast<uint8_t>(std::lround(a + t * (b - a))); };
  return {mix(kStops[i].r, kStops[i + 1].r), mix(kStops[i].g, kStops[i + 1].g), mix(kStops[i].b, kStops[i + 1].b)};
}

void draw_color_bar(Canvas& c, const cv::Rect2d& frame, double lo, double hi, const std::string& label,
                    const PlotStyle& st) {
  const int bands = 64;
  const double h = frame.height / bands;
  for (int k = 0; k < bands; ++k) {
    // Top is the high end.
    c.rect({frame.x, frame.y + k * h, frame.width, h + 0.5}, viridis(1.0 - (k + 0.5) / bands));
  }
  c.rect_outline(frame, palette::black, st.axis_px * 0.6);
  if (!(hi > lo)) hi = lo + 1;
  const auto ticks = Plot::nice_ticks(lo, hi, 4);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  double widest = 0;  // the label goes beyond the widest tick label, whatever the values' size
  for (double v : ticks) widest = std::max(widest, c.text_width(format_tick(v, step), st.small_px));
  for (double v : ticks) {
    const double y = frame.y + frame.height * (1.0 - (v - lo) / (hi - lo));
    c.polyline({{frame.x + frame.width, y}, {frame.x + frame.width + st.font_px * 0.3, y}}, palette::black, st.axis_px);
    c.text({frame.x + frame.width + st.font_px * 0.45, y + st.small_px * 0.35}, format_tick(v, step), st.small_px,
           palette::black, Align::left);
  }
  const cv::Point2d at{frame.x + frame.width + st.font_px * 0.45 + widest + st.small_px * 0.95,
                       frame.y + frame.height / 2};
  c.text(c.anchor_inside(at, label, st.small_px, Align::center, true), label, st.small_px, palette::black,
         Align::center, true);
}

}  // namespace magnav::render
