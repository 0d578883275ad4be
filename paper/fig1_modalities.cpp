#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/format.hpp"
#include "paper/paper_figures.hpp"
#include "paper/schematic.hpp"
#include "render/plot.hpp"
#include "sim/ir_model.hpp"
#include "sim/strip_field.hpp"

namespace magnav::paper {

namespace {

constexpr double kHalfSpanMm = 30;  // the lateral range drawn either side of the line

// The brightest light on the track (its spotlight), or the ambient where it has none.
double brightest_lux(const Track& t) {
  double lux = t.ambient_lux;
  for (const LightZone& z : t.light_zones) lux = std::max(lux, z.lux);
  return lux;
}

// The top view of the sensing end over its line: the line running up the page (the
// robot's travel), the sensors on their bar at their lateral positions (to scale).
void top_view(Canvas& c, const render::Plot& p, double y0, double y1, double line_w_mm, Rgb line_col,
              const std::vector<double>& right_mm, bool hall, double size) {
  const cv::Rect2d& f = p.frame();
  c.rect({f.x, y0, f.width, y1 - y0}, {226, 223, 216});
  c.rect({p.px(-line_w_mm / 2), y0, p.px(line_w_mm / 2) - p.px(-line_w_mm / 2), y1 - y0}, line_col);
  const double bar_y = y0 + (y1 - y0) * 0.64, mm = p.px(1) - p.px(0);
  const double bar_half = std::max(std::abs(right_mm.front()), std::abs(right_mm.back())) + (hall ? 6 : 8);
  c.rect({p.px(-bar_half), bar_y - 5 * mm, 2 * bar_half * mm, 10 * mm}, {20, 110, 50}, 0.85);
  for (double y : right_mm) {
    const double w = (hall ? 4.0 : 5.8) * mm, h = (hall ? 3.0 : 10.2) * mm;
    c.rect({p.px(y) - w / 2, bar_y - h / 2, w, h}, {242, 180, 30});
    c.rect_outline({p.px(y) - w / 2, bar_y - h / 2, w, h}, palette::black, 1.0);
  }
  // Travel, up the page.
  const double ax = f.x + f.width - size * 1.2;
  c.polyline({{ax, y1 - size * 0.6}, {ax, y0 + size * 1.2}}, palette::black, 2.0);
  c.fill_polygon({{ax, y0 + size * 0.5}, {ax - size * 0.35, y0 + size * 1.2}, {ax + size * 0.35, y0 + size * 1.2}},
                 palette::black);
  c.text({ax - size * 0.5, y0 + size * 1.3}, "travel", size * 0.8, palette::black, Align::right);
}

}  // namespace

Fig1Data fig1_data(const sim::Scenario& ir, const sim::Scenario& magnetic) {
  Fig1Data d;
  d.tape_width_mm = ir.track.line_width_mm;
  d.strip_width_mm = magnetic.strip.width_mm;
  d.ambient_lux = ir.track.ambient_lux;
  d.spot_lux = brightest_lux(ir.track);
  for (double y : ir.spec.robot.geometry.ir_positions_mm) d.ir_right_mm.push_back(-y);
  const sim::SensorGeometry& g = magnetic.spec.robot.geometry;
  for (int i = 0; i < g.hall_channels; ++i) d.hall_right_mm.push_back(-g.hall_positions_mm[i]);
  std::sort(d.ir_right_mm.begin(), d.ir_right_mm.end());
  std::sort(d.hall_right_mm.begin(), d.hall_right_mm.end());

  // The module's analog node, nominal (no noise, no potentiometer spread), across the tape.
  sim::IrSensorParams ip = ir.spec.robot.ir;
  ip.noise_v_rms = 0;
  ip.threshold_spread_v = 0;
  d.ir_threshold_v = ip.threshold_v;
  sim::IrModuleModel at_ambient, at_spot;
  at_ambient.init(ip, sim::Rng(1));
  at_spot.init(ip, sim::Rng(1));
  // The SS49E's output across the strip at the air gap, nominal (no spread, no noise).
  const sim::HallSensorParams& hp = magnetic.spec.robot.hall;
  const double gap = g.mount_height_mm - magnetic.strip.thickness_mm;
  const double sens = hp.sensitivity_mv_per_g_5v * 1e-3 * hp.supply_v / 5.0;
  d.hall_null_v = hp.supply_v / 2;
  for (double y = -kHalfSpanMm; y <= kHalfSpanMm + 1e-9; y += 0.25) {
    d.lateral_mm.push_back(y);
    at_ambient.update(y, d.tape_width_mm, d.ambient_lux);
    at_spot.update(y, d.tape_width_mm, d.spot_lux);
    d.ir_node_ambient_v.push_back(at_ambient.node_v());
    d.ir_node_spot_v.push_back(at_spot.node_v());
    d.hall_v.push_back(d.hall_null_v + sens * sim::strip_bz_gauss(magnetic.strip, y, gap));
  }
  return d;
}

void draw_fig1_modalities(Canvas& c, const Fig1Data& d) {
  const render::PlotStyle st = render::PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px, small = st.small_px;
  c.text({m * 0.5, m * 1.3}, "Two ways to follow a line: reflected infrared and the strip's magnetic field", st.font_px,
         palette::black, Align::left, false, true);
  const double left = m * 3.6, gap = m * 4.2, pw = (W - left - gap - m * 0.6) / 2;
  const double view_top = m * 3.0, view_bottom = H * 0.35, plot_top = view_bottom + m * 1.2,
               plot_h = H - plot_top - m * 2.9;
  const Rgb tape{15, 15, 18}, strip{150, 50, 45};

  for (int panel = 0; panel < 2; ++panel) {
    const bool hall = panel == 1;
    const double x0 = left + panel * (pw + gap);
    render::Plot p(c, {x0, plot_top, pw, plot_h}, st);
    double lo = 1e9, hi = -1e9;
    for (const std::vector<double>* v : {&d.ir_node_ambient_v, &d.ir_node_spot_v, &d.hall_v})
      if ((v == &d.hall_v) == hall)
        for (double x : *v) lo = std::min(lo, x), hi = std::max(hi, x);
    if (!hall) lo = std::min(lo, d.ir_threshold_v), hi = std::max(hi, d.ir_threshold_v);
    // Headroom above the curves for the legend.
    p.set_limits(-kHalfSpanMm, kHalfSpanMm, lo - (hi - lo) * 0.08, hi + (hi - lo) * (hall ? 0.95 : 1.0));
    const double line_w = hall ? d.strip_width_mm : d.tape_width_mm;
    c.text({x0, view_top - m * 0.4},
           hall ? "(b) five SS49E over the magnetic strip" : "(a) two TCRT5000 IR modules over black tape",
           small * 0.95, palette::black, Align::left, false, true);
    top_view(c, p, view_top, view_bottom, line_w, hall ? strip : tape, hall ? d.hall_right_mm : d.ir_right_mm, hall,
             small);
    p.shade_x(-line_w / 2, line_w / 2, hall ? strip : tape, 0.10,
              format(hall ? "strip, %.0f mm" : "tape, %.0f mm", line_w));
    if (hall) {
      p.line({-kHalfSpanMm, kHalfSpanMm}, {d.hall_null_v, d.hall_null_v}, palette::grey,
             format("no field, %.2f V", d.hall_null_v), 0.7, true);
      p.line(d.lateral_mm, d.hall_v, palette::blue,
             format("output at any light (%.0f or %.0f lux)", d.ambient_lux, d.spot_lux));
      for (double y : d.hall_right_mm) {
        const auto it = std::lower_bound(d.lateral_mm.begin(), d.lateral_mm.end(), y - 1e-9);
        p.marker(y, d.hall_v[static_cast<std::size_t>(it - d.lateral_mm.begin())], palette::blue);
      }
      p.axes("lateral position (mm, + right)", "SS49E output (V)");
    } else {
      p.line({-kHalfSpanMm, kHalfSpanMm}, {d.ir_threshold_v, d.ir_threshold_v}, palette::grey,
             format("threshold %.2f V: above it, on the line", d.ir_threshold_v), 0.7, true);
      p.line(d.lateral_mm, d.ir_node_ambient_v, palette::blue, format("room light, %.0f lux", d.ambient_lux));
      p.line(d.lateral_mm, d.ir_node_spot_v, palette::orange, format("spotlight, %.0f lux", d.spot_lux));
      for (double y : d.ir_right_mm) p.vline(y, palette::grey, "", true);
      p.axes("lateral position (mm, + right)", "module node (V)");
    }
    p.legend(render::Corner::top_right);
  }
}

}  // namespace magnav::paper
