#include <algorithm>
#include <cmath>

#include "core/format.hpp"
#include "paper/paper_figures.hpp"
#include "paper/wording.hpp"
#include "render/plot.hpp"
#include "render/track_plot.hpp"

namespace magnav::paper {

using namespace render;

namespace {

// "semicircle" for half a turn, else "120° arc".
std::string arc_name(const TrackPiece& piece) {
  const double deg = std::abs(rad_to_deg(piece.turn_rad));
  return std::abs(deg - 180.0) < 0.5 ? std::string("semicircle") : format("%.0f° arc", deg);
}

}  // namespace

void draw_fig6_track(Canvas& c, const Track& t) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px;
  Plot p(c, {m, m * 1.8, W - 2 * m, H - 3 * m}, st);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const Vec2& q : track_polyline(t, 20))
    x0 = std::min(x0, q.x_mm), x1 = std::max(x1, q.x_mm), y0 = std::min(y0, q.y_mm), y1 = std::max(y1, q.y_mm);
  for (const LightZone& z : t.light_zones)
    y1 = std::max(y1, z.centre.y_mm + z.radius_mm), x1 = std::max(x1, z.centre.x_mm + z.radius_mm);
  set_equal_aspect_limits(p, x0 - 250, x1 + 520, y0 - 120, y1 + 80);
  draw_light_zones(p, t);
  draw_track_line(p, t, palette::black, std::max(2.0, t.line_width_mm * (p.px(1) - p.px(0))));
  for (const LightZone& z : t.light_zones) {
    const cv::Point2d at{p.px(z.centre.x_mm), p.py(z.centre.y_mm + z.radius_mm) - st.small_px * 0.4};
    p.label_near(at, z.name + ": " + format("%.0f", z.lux) + " lux", palette::brown, Align::center);
  }
  for (const TrackPiece& piece : t.pieces) {
    const Vec2 a = piece.start.position;
    if (piece.kind == PieceKind::vertex) {
      p.marker(a.x_mm, a.y_mm, palette::red,
               format("%.0f° vertex, s = %.0f mm", std::abs(rad_to_deg(piece.turn_rad)), piece.s_start_mm));
    } else if (piece.kind == PieceKind::arc) {
      const Pose2 mid = track_pose_at(t, (piece.s_start_mm + piece.s_end_mm) / 2);
      const cv::Point2d at{p.px(mid.position.x_mm) + st.small_px * 0.6, p.py(mid.position.y_mm)};
      p.label_near(at, arc_name(piece) + format(" r = %.1f mm", piece.radius_mm), palette::blue);
      p.label_near({at.x, at.y + st.small_px * 1.2},
                   format("s = %.0f", piece.s_start_mm) + format("-%.0f mm", piece.s_end_mm), palette::blue);
    } else {
      const Pose2 mid = track_pose_at(t, (piece.s_start_mm + piece.s_end_mm) / 2);
      const Vec2 n = left_normal(mid.heading_rad);
      const double off = piece.s_end_mm - piece.s_start_mm > 200 ? -60 : 45;
      const cv::Point2d at{p.px(mid.position.x_mm + off * n.x_mm),
                           p.py(mid.position.y_mm + off * n.y_mm) + st.small_px * 0.35};
      p.label_near(at, format("%.0f mm", piece.s_end_mm - piece.s_start_mm), palette::black, Align::center);
    }
  }
  p.marker(t.start.position.x_mm, t.start.position.y_mm, palette::green, "start");
  const Pose2 end = track_pose_at(t, t.length_mm);
  p.marker(end.position.x_mm, end.position.y_mm, palette::green, format("end, %.0f mm", t.length_mm));
  c.text({m, m * 1.2},
         format("Benchmark track: %.0f mm wide line", t.line_width_mm) + format(", %.0f mm long", t.length_mm),
         st.font_px, palette::black, Align::left, false, true);
  // Scale bar: 200 mm.
  const double sb = p.px(200) - p.px(0), bx = p.frame().x + st.font_px,
               by = p.frame().y + p.frame().height - st.font_px;
  p.draw_in(Layer::labels, [=](Canvas& cv) {
    cv.polyline({{bx, by}, {bx + sb, by}}, palette::black, st.line_px);
    cv.text({bx + sb / 2, by - st.small_px * 0.4}, "200 mm", st.small_px, palette::black, Align::center);
  });
}

}  // namespace magnav::paper
