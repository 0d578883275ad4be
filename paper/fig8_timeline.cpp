#include <algorithm>

#include "core/format.hpp"
#include "paper/paper_figures.hpp"
#include "render/plot.hpp"

namespace magnav::paper {

using namespace render;

void draw_fig8_timeline(Canvas& c, const sim::Trace& dual, const sim::Trace& single, const TimelineRates& rates) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), left = st.font_px * 5.2, right = st.font_px;
  const double span_ms = 60.0;
  auto panel = [&](const sim::Trace& tr, double top, double height, const std::string& title, int rows) {
    Plot p(c, {left, top, W - left - right, height}, st);
    p.set_limits(0, span_ms, 0, rows);
    std::vector<double> ticks;
    std::vector<std::string> labels;
    for (int r = 0; r < rows; ++r) {
      ticks.push_back(rows - r - 0.5);
      labels.push_back(r == 0 ? "core 0" : "core 1");
    }
    p.set_y_ticks(ticks, labels);
    const int64_t start = tr.spans.empty() ? 0 : tr.spans.front().start_us;
    for (const sim::TaskSpan& s : tr.spans) {
      const double a = static_cast<double>(s.start_us - start) / 1000.0,
                   b = static_cast<double>(s.end_us - start) / 1000.0;
      if (b < 0 || a > span_ms) continue;
      const double row = rows - s.core - 1;
      const Rgb col = s.task == sim::TaskId::balance ? palette::blue : palette::orange;
      const cv::Rect2d box{p.px(std::max(0.0, a)), p.py(row + 0.8), p.px(std::min(span_ms, b)) - p.px(std::max(0.0, a)),
                           p.py(row + 0.2) - p.py(row + 0.8)};
      p.draw_in(Layer::data, [box, col](Canvas& cv) { cv.rect(box, col, 0.9); });
    }
    for (const sim::QueueEvent& e : tr.queue) {
      const double t = static_cast<double>(e.t_us - start) / 1000.0;
      if (t < 0 || t > span_ms) continue;
      const double row = e.send ? rows - (rows > 1 ? 2 : 1) : rows - 1;
      const double y = e.send ? p.py(row + 0.1) : p.py(row + 0.9);
      const double s = st.small_px * 0.35;
      const std::vector<cv::Point2d> tri = {{p.px(t) - s, y - s}, {p.px(t) + s, y - s}, {p.px(t), y + s}};
      p.draw_in(Layer::data,
                [tri, send = e.send](Canvas& cv) { cv.fill_polygon(tri, send ? palette::red : palette::green); });
    }
    p.axes("time (ms)", "", title);
  };
  const double ph = (H - st.font_px * 9.5) / 2;
  panel(dual, st.font_px * 1.8, ph,
        format("(a) Dual core: balance %.0f Hz on core 0, navigation %.0f Hz on core 1", rates.balance_hz,
               rates.navigation_hz),
        2);
  panel(single, st.font_px * 6.2 + ph, ph * 0.6, "(b) Single core: navigation inside the balance loop", 1);
  // Key.
  const double ky = H - st.font_px * 0.9;
  double kx = left;
  for (auto [col, label] :
       {std::pair{palette::blue, "balance task"}, std::pair{palette::orange, "navigation task (ADC polling)"},
        std::pair{palette::red, "xQueueSend"}, std::pair{palette::green, "xQueueReceive"}}) {
    c.rect({kx, ky - st.small_px * 0.8, st.small_px, st.small_px * 0.8}, col, 0.9);
    c.text({kx + st.small_px * 1.4, ky}, label, st.small_px, palette::black, Align::left);
    kx += st.small_px * 2.2 + c.text_width(label, st.small_px);
  }
}

}  // namespace magnav::paper
