#include <algorithm>
#include <string>
#include <vector>

#include "core/format.hpp"
#include "paper/paper_figures.hpp"
#include "paper/schematic.hpp"
#include "render/plot.hpp"

namespace magnav::paper {

Fig7Data fig7_data(const sim::Scenario& ir, const sim::Scenario& magnetic) {
  Fig7Data d;
  d.ir_clearance_mm = ir.spec.robot.geometry.mount_height_mm;
  d.tape_width_mm = ir.track.line_width_mm;
  d.hall_clearance_mm = magnetic.spec.robot.geometry.mount_height_mm;
  d.strip_thickness_mm = magnetic.strip.thickness_mm;
  d.strip_width_mm = magnetic.strip.width_mm;
  return d;
}

namespace {

// One panel: the floor, the line on it (flush tape, or the strip standing `line_mm` high),
// the sensor board at `clearance_mm`, and its dimensions; `mm` pixels a millimetre.
void panel(Canvas& c, double x0, double width, double floor_y, double mm, const std::string& title,
           const std::string& sensor, double clearance_mm, double line_w_mm, double line_mm, Rgb line_col,
           double size) {
  const double cx = x0 + width * 0.45;
  const double board_y = floor_y - clearance_mm * mm;
  c.text({x0, board_y - 1.6 * mm - size * 2.6}, title, size * 1.1, palette::black, Align::left, false, true);
  // The floor: a band below the surface line.
  c.rect({x0, floor_y, width, size * 0.6}, {215, 212, 205});
  c.polyline({{x0, floor_y}, {x0 + width, floor_y}}, palette::black, 2.0);
  // The line on the floor, to scale (a flush tape gets a hairline's height to be seen).
  const double lh = std::max(line_mm, 0.15) * mm;
  c.rect({cx - line_w_mm / 2 * mm, floor_y - lh, line_w_mm * mm, lh}, line_col);
  // The sensor board (1.6 mm of PCB) at the clearance, its sensors on the underside.
  c.rect({x0 + width * 0.2, board_y - 1.6 * mm, width * 0.6, 1.6 * mm}, {20, 110, 50});
  c.text({cx, board_y - 1.6 * mm - size * 0.5}, sensor, size * 0.85, palette::black, Align::center);
  vertical_dimension(c, x0 + width * 0.1, board_y, floor_y, format("%.1f mm", clearance_mm), size, palette::black);
  c.text({x0 + width * 0.1, floor_y + size * 1.9}, "clearance", size * 0.8, palette::black, Align::center);
  if (line_mm > 0) {
    const double x = cx + line_w_mm / 2 * mm + size;
    vertical_dimension(c, x, board_y, floor_y - lh, format("%.1f mm air gap", clearance_mm - line_mm), size,
                       palette::blue);
    vertical_dimension(c, x, floor_y - lh, floor_y, format("%.1f mm strip", line_mm), size * 0.85, palette::brown);
  }
  c.text({cx, floor_y + size * 1.9}, format("%.0f mm wide", line_w_mm), size * 0.8, line_col, Align::center);
}

}  // namespace

void draw_fig7_mounting(Canvas& c, const Fig7Data& d) {
  const render::PlotStyle st = render::PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px;
  c.text({m * 0.5, m * 1.3}, "Sensor mounting and clearances (heights and the line's width to scale)", st.font_px,
         palette::black, Align::left, false, true);
  // One scale for both panels: the taller clearance and the wider line fit.
  const double tallest = std::max(d.ir_clearance_mm, d.hall_clearance_mm);
  const double widest = std::max(d.tape_width_mm, d.strip_width_mm);
  const double pw = W / 2 - m * 1.5, floor_y = H - m * 2.6;
  const double mm = std::min((floor_y - m * 6.5) / (tallest + 1.6), pw * 0.36 / widest);
  panel(c, m * 0.5, pw, floor_y, mm, "(a) IR modules over black tape", "IR modules (TCRT5000)", d.ir_clearance_mm,
        d.tape_width_mm, 0.0, {15, 15, 18}, st.small_px);
  panel(c, W / 2 + m, pw, floor_y, mm, "(b) Hall array over the magnetic strip", "SS49E Hall array",
        d.hall_clearance_mm, d.strip_width_mm, d.strip_thickness_mm, {150, 50, 45}, st.small_px);
}

}  // namespace magnav::paper
