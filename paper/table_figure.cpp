#include <algorithm>
#include <cmath>

#include "paper/paper_figures.hpp"
#include "render/plot.hpp"

namespace magnav::paper {

using namespace render;

namespace {

// The table's layout at a width: its margin and row height, from the font size.
struct TableLayout {
  double font_px, margin, row;
  explicit TableLayout(int width) {
    const PlotStyle st = PlotStyle::for_width(width);
    font_px = st.font_px, margin = st.font_px * 0.6, row = st.font_px * 1.55;
  }
};

}  // namespace

int table_height_px(int width, const ResultsTable& t) {
  const TableLayout l(width);
  // Title, its gap, the header row, the rows, and a margin under the last rule.
  const double bottom =
      l.margin + l.font_px * 1.3 + l.row * 0.6 + l.row * (1.0 + static_cast<double>(t.metric_names.size())) + l.margin;
  return static_cast<int>(std::ceil(bottom));
}

void draw_table(Canvas& c, const ResultsTable& t) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const TableLayout l(c.width());
  const double W = c.width(), m = l.margin, row = l.row;
  double first = c.text_width("Performance Metric", st.font_px, true);
  for (const auto& name : t.metric_names) first = std::max(first, c.text_width(name, st.font_px));
  first += 2 * m;
  const double col = (W - 2 * m - first) / static_cast<double>(std::max<std::size_t>(1, t.run_names.size()));
  double y = m + st.font_px * 1.3;
  c.text({m, y}, "TABLE I. Comparative performance metrics (from the simulated runs)", st.font_px, palette::black,
         Align::left, false, true);
  y += row * 0.6;
  auto hline = [&](double yy) { c.polyline({{m, yy}, {W - m, yy}}, palette::black, st.axis_px); };
  hline(y);
  y += row;
  c.text({2 * m, y - row * 0.3}, "Performance Metric", st.font_px, palette::black, Align::left, false, true);
  for (std::size_t k = 0; k < t.run_names.size(); ++k) {
    c.text({m + first + col * (static_cast<double>(k) + 0.5), y - row * 0.3}, t.run_names[k], st.font_px,
           palette::black, Align::center, false, true);
  }
  hline(y);
  for (std::size_t r = 0; r < t.metric_names.size(); ++r) {
    y += row;
    if (r % 2 == 1) c.rect({m, y - row, W - 2 * m, row}, {244, 244, 244});
    c.text({2 * m, y - row * 0.3}, t.metric_names[r], st.font_px, palette::black, Align::left);
    for (std::size_t k = 0; k < t.cells[r].size(); ++k) {
      c.text({m + first + col * (static_cast<double>(k) + 0.5), y - row * 0.3}, t.cells[r][k], st.font_px,
             palette::black, Align::center);
    }
  }
  hline(y);
}

}  // namespace magnav::paper
