#include <algorithm>
#include <cmath>

#include "core/atomic_file.hpp"
#include "core/format.hpp"
#include "experiments/studies.hpp"
#include "paper/jobs.hpp"
#include "paper/wording.hpp"
#include "render/figure_file.hpp"
#include "render/plot.hpp"

namespace magnav::paper {

namespace {

using experiments::StudyCurve;
using experiments::StudyPanel;
using experiments::StudyResult;

// A study's panels stacked, one curve per series; completion on a 0-1 axis, decades
// labelled on a log-x axis.
void draw_study(render::Canvas& c, const StudyResult& s) {
  using namespace render;
  const auto st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), left = st.font_px * 4.6, right = st.font_px * 2.4;
  const double gap = st.font_px * 3.6, top0 = st.font_px * 2.6;
  const double np = static_cast<double>(s.panels.size());
  const double ph = (H - top0 - st.font_px * 3.4 - gap * (np - 1)) / np;
  c.text({st.font_px * 0.5, st.font_px * 1.3}, s.title,
         c.size_to_fit(s.title, st.font_px, c.width() - st.font_px, true), palette::black, Align::left, false, true);
  const auto tx = [&](double x) { return s.log_x ? std::log10(x) : x; };
  for (std::size_t i = 0; i < s.panels.size(); ++i) {
    const std::string& key = s.panels[i].series;
    Plot p(c, {left, top0 + static_cast<double>(i) * (ph + gap), W - left - right, ph}, st);
    double lo = 1e18, hi = -1e18;
    for (const StudyCurve& cv : s.curves) {
      for (double y : cv.series.at(key)) {
        if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
      }
    }
    if (key == "completion") lo = 0, hi = 1;
    if (!(hi > lo)) hi = lo + 1;
    const double pad = (hi - lo) * 0.08;
    double x0 = 1e300, x1 = -1e300;
    for (const StudyCurve& cv : s.curves) x0 = std::min(x0, tx(cv.x.front())), x1 = std::max(x1, tx(cv.x.back()));
    p.set_limits(x0, x1, std::min(0.0, lo - pad), hi + pad);
    if (s.log_x) {
      std::vector<double> ticks;
      std::vector<std::string> labels;
      for (int d = static_cast<int>(std::ceil(x0)); d <= static_cast<int>(std::floor(x1)); ++d) {
        ticks.push_back(d);
        labels.push_back(with_thousands(std::pow(10.0, d)));
      }
      p.set_x_ticks(ticks, labels);
    }
    for (const StudyCurve& cv : s.curves) {
      std::vector<double> xs;
      for (double x : cv.x) xs.push_back(tx(x));
      p.line(xs, cv.series.at(key), palette::cycle(cv.color), cv.name);
    }
    p.axes(i + 1 == s.panels.size() ? s.x_label : "", s.panels[i].label);
    if (i == 0) p.legend(Corner::bottom_left);
  }
}

}  // namespace

std::vector<std::string> run_studies_job(const StudiesJob& job, const Log& log) {
  auto font = render::Font::load_default();
  experiments::StudyOptions o;
  o.scenarios = job.scenarios;
  o.out = job.out;
  o.seeds = job.seeds;
  o.jobs = job.jobs;
  o.log = log;
  std::vector<std::string> summaries;
  for (auto study :
       {experiments::light_study, experiments::air_gap_study, experiments::speed_study, experiments::scheduling_study,
        experiments::tune_study, experiments::adaptive_steering_study, experiments::adaptive_gains_study}) {
    const StudyResult s = study(o);
    const std::string dir = job.out + "/" + s.folder;
    render::write_figure(
        dir, s.folder, 1050, 1300, font, [&](render::Canvas& c) { draw_study(c, s); }, log);
    write_file_atomically(dir + "/summary.md", s.summary_md);
    for (const auto& [name, contents] : s.files) write_file_atomically(dir + "/" + name, contents);
    summaries.push_back(s.summary_md);
  }
  return summaries;
}

}  // namespace magnav::paper
