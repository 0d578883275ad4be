#include <algorithm>
#include <cmath>

#include "core/format.hpp"
#include "firmware/hall_estimator.hpp"
#include "paper/paper_figures.hpp"
#include "paper/wording.hpp"
#include "render/plot.hpp"
#include "sim/strip_field.hpp"

namespace magnav::paper {

using namespace render;

Fig5Data fig5_data(const sim::Scenario& sc) {
  const sim::SensorGeometry& g = sc.spec.robot.geometry;
  const sim::HallSensorParams& hp = sc.spec.robot.hall;
  const double gap = g.mount_height_mm - sc.strip.thickness_mm;
  const double sens = hp.sensitivity_mv_per_g_5v * 1e-3 * hp.supply_v / 5.0, null = hp.supply_v / 2;
  // Nominal sensors (no spread, no noise): what the formula sees in principle.
  Fig5Data d;
  d.volts.resize(static_cast<std::size_t>(g.hall_channels));
  for (int i = 0; i < g.hall_channels; ++i) d.channel_positions_mm.push_back(g.hall_positions_mm[i]);
  fw::HallParams raw_p = sc.spec.robot.firmware.hall, cal_p = sc.spec.robot.firmware.hall;
  raw_p.mode = static_cast<int32_t>(fw::HallMode::raw);
  cal_p.mode = static_cast<int32_t>(fw::HallMode::calibrated);
  const double peak = sim::strip_bz_gauss(sc.strip, 0.0, gap);
  for (int i = 0; i < g.hall_channels; ++i) {
    cal_p.null_v[i] = static_cast<float>(null);
    cal_p.gain_per_v[i] = static_cast<float>(1.0 / (sens * peak));
  }
  fw::HallEstimator raw, cal;
  raw.configure(raw_p);
  cal.configure(cal_p);
  for (double x = -30; x <= 30.001; x += 0.25) {
    float v[fw::kMaxHallChannels];
    for (int i = 0; i < g.hall_channels; ++i) {
      v[i] = static_cast<float>(null + sens * sim::strip_bz_gauss(sc.strip, g.hall_positions_mm[i] - x, gap));
      d.volts[static_cast<std::size_t>(i)].push_back(v[i]);
    }
    d.offset_mm.push_back(x);
    d.estimate_raw_mm.push_back(raw.update(v).line_mm);
    fw::LineEstimate e = cal.update(v);
    d.estimate_calibrated_mm.push_back(e.present ? e.line_mm : NAN);
  }
  return d;
}

void draw_fig5_hall_array(Canvas& c, const Fig5Data& d) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), left = st.font_px * 4.2, right = st.font_px * 0.8;
  Plot top(c, {left, st.font_px * 1.6, W - left - right, H * 0.40}, st);
  double vmin = 1e9, vmax = -1e9;
  for (const auto& ch : d.volts)
    for (double v : ch) vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  // Headroom above the peaks for the legend: it lists every channel.
  top.set_limits(-30, 30, vmin - 0.01, vmax + (vmax - vmin) * 0.75);
  const Rgb colors[] = {palette::blue,   palette::orange, palette::green, palette::red,
                        palette::purple, palette::brown,  palette::grey,  palette::black};
  for (std::size_t i = 0; i < d.volts.size(); ++i) {
    top.line(d.offset_mm, d.volts[i], colors[i % 8],
             "V" + std::to_string(i + 1) + " at x = " + format("%.0f mm", d.channel_positions_mm[i]));
  }
  top.axes(
      "", "SS49E output (V)",
      "(a) " + capitalised_count(static_cast<int>(d.volts.size())) + " Hall voltages vs lateral offset of the strip");
  top.legend();
  Plot bottom(c, {left, H * 0.40 + st.font_px * 4.4, W - left - right, H * 0.60 - st.font_px * 7.6}, st);
  bottom.set_limits(-30, 30, -25, 30);  // headroom for the legend
  bottom.line({-30, 30}, {-30, 30}, palette::grey, "true offset", 0.7, true);
  bottom.line(d.offset_mm, d.estimate_calibrated_mm, palette::blue, "E_pos, calibrated per sensor (null, gain)");
  bottom.line(d.offset_mm, d.estimate_raw_mm, palette::red, "E_pos as printed (raw volts)");
  bottom.axes("line offset under the array (mm, + left)", "E_pos (mm)", "(b) Weighted-average position");
  bottom.legend(Corner::top_left);
}

}  // namespace magnav::paper
