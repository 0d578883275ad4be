// The validation's two figures: each cell's 90 % band against the paper's value (on a
// log axis of model / paper, so cells in mm, mm s and degrees share one), and which
// parameter moves which cell (Morris mu* relative to the cell's median).
#include <algorithm>
#include <cmath>

#include "core/format.hpp"
#include "experiments/validation_report.hpp"
#include "paper/paper_figures.hpp"
#include "render/colormap.hpp"
#include "render/plot.hpp"

namespace magnav::paper {

namespace {

using experiments::CellResult;
using experiments::CellRole;

// The number a cell is drawn against: the paper's value or its bound; status cells have none.
std::optional<double> reference_of(const CellResult& c) {
  if (c.cell.paper.value) return *c.cell.paper.value;
  if (c.cell.paper.upper_bound) return *c.cell.paper.upper_bound;
  return std::nullopt;
}

render::Rgb role_color(CellRole r) {
  switch (r) {
    case CellRole::calibrated:
      return render::palette::grey;
    case CellRole::input:
      return render::palette::green;
    case CellRole::predicted:
      return render::palette::blue;
    case CellRole::landmark:
      return render::palette::orange;
  }
  return render::palette::black;
}

}  // namespace

void draw_validation_bands(render::Canvas& c, const experiments::ValidationResult& r) {
  using namespace render;
  const auto st = PlotStyle::for_width(c.width());
  std::vector<const CellResult*> rows;
  for (const CellResult& cell : r.cells) {
    // Table I's cells: the landmarks (other units, some bounds at zero) are in hypotheses.md.
    if (cell.cell.role != CellRole::landmark && reference_of(cell) && cell.band.runs > 0) rows.push_back(&cell);
  }
  double label_w = 0;
  for (const CellResult* cell : rows) label_w = std::max(label_w, c.text_width(cell->cell.name, st.small_px));
  const double left = label_w + st.font_px * 1.2, top = st.font_px * 2.6, right = st.font_px * 1.2;
  const double bottom = st.font_px * 5.2;
  c.text({st.font_px * 0.5, st.font_px * 1.3},
         format("Table I: the model's 90 %% band over %zu parameter sets against the paper", r.sample_values.size()),
         st.font_px, palette::black, Align::left, false, true);
  Plot p(c, {left, top, c.width() - left - right, c.height() - top - bottom}, st);
  const double n = static_cast<double>(rows.size());
  // Row i at y = n - 1 - i: the first cell on top.
  p.set_limits(std::log10(0.1), std::log10(10.0), -0.6, n - 0.4);
  std::vector<double> xt, yt;
  std::vector<std::string> xl, yl;
  for (double v : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0}) xt.push_back(std::log10(v)), xl.push_back(format("%g", v));
  for (std::size_t i = 0; i < rows.size(); ++i)
    yt.push_back(n - 1 - static_cast<double>(i)), yl.push_back(rows[i]->cell.name);
  p.set_x_ticks(xt, xl);
  p.set_y_ticks(yt, yl);
  p.axes("model / paper, log scale (the pitch: / its bound)", "");
  p.vline(0.0, palette::black, "", true);
  const auto clamp_log = [](double v) { return std::log10(std::clamp(v, 0.1, 10.0)); };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const CellResult& cell = *rows[i];
    const double ref = *reference_of(cell), y = n - 1 - static_cast<double>(i);
    const Rgb col = role_color(cell.cell.role);
    p.line({clamp_log(cell.band.p05 / ref), clamp_log(cell.band.p95 / ref)}, {y, y}, col, "", 5.0);
    p.marker(clamp_log(cell.band.median / ref), y, palette::black);
  }
  // The roles' colours, as a legend under the axis.
  double x = left;
  const double ly = c.height() - st.font_px * 1.0;
  for (CellRole role : {CellRole::predicted, CellRole::calibrated, CellRole::input}) {
    c.rect({x, ly - st.small_px * 0.8, st.font_px * 1.4, st.small_px * 0.8}, role_color(role));
    const std::string t = experiments::cell_role_name(role);
    c.text({x + st.font_px * 1.7, ly}, t, st.small_px, palette::black, Align::left, false, false);
    x += st.font_px * 2.4 + c.text_width(t, st.small_px);
  }
  c.text({x + st.font_px, ly}, "bar: 5-95 %; dot: median", st.small_px, palette::black, Align::left, false, false);
}

void draw_validation_sensitivity(render::Canvas& c, const experiments::ValidationSpec& spec,
                                 const experiments::ValidationResult& r) {
  using namespace render;
  const auto st = PlotStyle::for_width(c.width());
  const std::size_t k = spec.parameters.size();
  std::vector<const CellResult*> cols;
  for (const CellResult& cell : r.cells) {
    if (cell.cell.role == CellRole::landmark) continue;  // Table I's cells; validation.md has the landmarks' rows
    if (!cell.band.share && cell.band.runs > 0 && std::fabs(cell.band.median) > 0) cols.push_back(&cell);
  }
  double label_w = 0, name_h = 0;
  for (const auto& p : spec.parameters) label_w = std::max(label_w, c.text_width(p.path, st.small_px));
  for (const CellResult* cell : cols) name_h = std::max(name_h, c.text_width(cell->cell.name, st.small_px));
  const double left = label_w + st.font_px, top = st.font_px * 2.4 + name_h + st.small_px, bar_w = st.font_px * 0.8;
  const double right = st.font_px * 5.5;  // the colour bar and its label
  const double cell_w = (c.width() - left - right) / static_cast<double>(std::max<std::size_t>(1, cols.size()));
  const double cell_h = (c.height() - top - st.font_px * 1.0) / static_cast<double>(k + 1);
  c.text({st.font_px * 0.5, st.font_px * 1.3},
         "What moves each cell: Morris mu* over the prior's range, / the cell's median", st.font_px, palette::black,
         Align::left, false, true);
  constexpr double kTop = 0.5;  // the colour scale's top: half the cell's median or more
  for (std::size_t j = 0; j < cols.size(); ++j) {
    const double x = left + cell_w * static_cast<double>(j);
    c.text({x + cell_w / 2, top - st.small_px * 0.6}, cols[j]->cell.name, st.small_px, palette::black, Align::left,
           true, false);
    const double median = std::fabs(cols[j]->band.median);
    for (std::size_t i = 0; i <= k; ++i) {
      const double mu = i < k ? cols[j]->sensitivity[i].mu_star : cols[j]->seed_noise.mu_star;
      const double f = std::min(1.0, mu / median / kTop);
      const double y = top + cell_h * static_cast<double>(i);
      c.rect({x + 1, y + 1, cell_w - 2, cell_h - 2}, viridis(f));
      if (mu / median >= 0.05) {
        c.text({x + cell_w / 2, y + cell_h * 0.72}, format("%.2f", mu / median), st.small_px * 0.8,
               f > 0.6 ? palette::black : Rgb{255, 255, 255}, Align::center, false, false);
      }
    }
  }
  for (std::size_t i = 0; i <= k; ++i) {
    const std::string name = i < k ? spec.parameters[i].path : "(the seed alone: noise)";
    c.text({left - st.font_px * 0.4, top + cell_h * (static_cast<double>(i) + 0.72)}, name, st.small_px, palette::black,
           Align::right, false, false);
  }
  draw_color_bar(c, {c.width() - right + st.font_px * 0.8, top, bar_w, cell_h * static_cast<double>(k + 1)}, 0, kTop,
                 "mu* / median (0.5 and over: the top colour)", st);
}

}  // namespace magnav::paper
