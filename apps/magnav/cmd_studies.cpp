// magnav studies: questions the paper leaves open, each a sweep, a figure and a summary.
// So far: the light study (where does each modality break as the spotlight brightens?).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/magnav/commands.hpp"
#include "apps/magnav/run_scoring.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "render/figures.hpp"
#include "render/plot.hpp"
#include "sim/sweep.hpp"

namespace magnav::cli {

namespace {

struct StudiesArgs {
  std::string scenarios = "scenarios";
  std::string out = "out/studies";
  int seeds = 30;
  int jobs = 2;
};

struct LuxPoint {
  double lux = 0;
  double completion = 0;       // fraction of seeds that completed the track
  double median_rmse_mm = 0;   // over what was run
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Completion rate and RMSE of one scenario over the spotlight's lux, `seeds` runs a point.
std::vector<LuxPoint> lux_curve(const std::string& scenario, const std::vector<double>& lux, int seeds, int jobs,
                                const std::string& cache) {
  sim::SweepSpec spec;
  spec.name = "lux";
  spec.scenario_source = scenario;
  spec.scenario = sim::resolve_scenario_file(scenario);
  for (int s = 1; s <= seeds; ++s) spec.seeds.push_back(static_cast<uint64_t>(s));
  sim::GridAxis axis{"environment.light_zone_lux", {}};
  for (double l : lux) axis.values.emplace_back(l);
  spec.grid.push_back(axis);
  spec.columns = {"status", "overall.rmse_mm"};
  const auto runs = sim::expand_sweep(spec);
  sim::SweepControl control;
  control.cache_dir = cache;
  const auto outcome = sim::run_sweep(
      spec, runs, jobs, [](const sim::Scenario& sc, const sim::RunResult& r) { return score_run(r, sc, "(study)").metrics; },
      [&](std::size_t d, std::size_t t) {
        if (d == t || d % std::max<std::size_t>(1, t / 5) == 0) std::fprintf(stderr, "studies: lux, %s: %zu/%zu runs\n", scenario.c_str(), d, t);
      },
      control);
  std::vector<LuxPoint> out;
  for (std::size_t p = 0; p < lux.size(); ++p) {
    LuxPoint pt{lux[p], 0, 0};
    std::vector<double> rmse;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (runs[k].grid_values[0].get<double>() != lux[p]) continue;
      const auto& m = outcome.results[k];
      pt.completion += m["status"] == "completed" ? 1.0 / seeds : 0.0;
      if (m["overall"]["rmse_mm"].is_number()) rmse.push_back(m["overall"]["rmse_mm"].get<double>());
    }
    pt.median_rmse_mm = median(rmse);
    out.push_back(pt);
  }
  return out;
}

// Lux at which completion first falls through 50 %, interpolated in log10(lux); < 0 if never.
double half_completion_lux(const std::vector<LuxPoint>& c) {
  for (std::size_t i = 1; i < c.size(); ++i) {
    if (c[i - 1].completion >= 0.5 && c[i].completion < 0.5) {
      const double a = std::log10(c[i - 1].lux), b = std::log10(c[i].lux);
      const double f = (c[i - 1].completion - 0.5) / (c[i - 1].completion - c[i].completion);
      return std::pow(10.0, a + f * (b - a));
    }
  }
  return -1;
}

std::string fmt(const char* f, double v) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

int run_studies(const StudiesArgs& a) {
  std::vector<double> lux;
  for (int k = 0; k <= 15; ++k) lux.push_back(std::round(100.0 * std::pow(10.0, k / 5.0)));  // 100 .. 100,000, 5 a decade
  const std::string dir = a.out + "/lux";
  auto font = render::Font::load_default();
  const auto ir = lux_curve(a.scenarios + "/paper-ir.json", lux, a.seeds, a.jobs, dir + "/runs-ir");
  const auto mag = lux_curve(a.scenarios + "/paper-magnetic.json", lux, a.seeds, a.jobs, dir + "/runs-magnetic");
  const double ir_half = half_completion_lux(ir), mag_half = half_completion_lux(mag);

  render::write_figure(dir, "lux", 1050, 1200, font, [&](render::Canvas& c) {
    const auto st = render::PlotStyle::for_width(c.width());
    const double W = c.width(), H = c.height(), left = st.font_px * 4.2;
    std::vector<double> ticks;
    std::vector<std::string> labels;
    for (int d = 2; d <= 5; ++d) {
      ticks.push_back(d);
      labels.push_back(d == 2 ? "100" : d == 3 ? "1,000" : d == 4 ? "10,000" : "100,000");
    }
    auto series = [&](const std::vector<LuxPoint>& v, auto get) {
      std::pair<std::vector<double>, std::vector<double>> xy;
      for (const auto& p : v) xy.first.push_back(std::log10(p.lux)), xy.second.push_back(get(p));
      return xy;
    };
    render::Plot top(c, {left, st.font_px * 1.8, W - left - st.font_px * 2.4, H * 0.42}, st);
    top.set_limits(2, 5, -0.05, 1.05);
    top.set_x_ticks(ticks, labels);
    auto [xi, yi] = series(ir, [](const LuxPoint& p) { return p.completion; });
    auto [xm, ym] = series(mag, [](const LuxPoint& p) { return p.completion; });
    top.line(xm, ym, render::palette::blue, "magnetic");
    top.line(xi, yi, render::palette::orange, "IR");
    if (ir_half > 0) top.vline(std::log10(ir_half), render::palette::red, fmt("IR 50 %% at %.0f lux", ir_half));
    top.axes("", "completion rate", fmt("(a) Completion over %.0f seeds a point", a.seeds));
    top.legend(render::Corner::bottom_left);
    render::Plot bottom(c, {left, H * 0.42 + st.font_px * 4.6, W - left - st.font_px * 2.4, H * 0.58 - st.font_px * 7.8}, st);
    double ymax = 1;
    for (const auto& p : ir) ymax = std::max(ymax, std::isfinite(p.median_rmse_mm) ? p.median_rmse_mm : 0.0);
    for (const auto& p : mag) ymax = std::max(ymax, std::isfinite(p.median_rmse_mm) ? p.median_rmse_mm : 0.0);
    bottom.set_limits(2, 5, 0, ymax * 1.15);
    bottom.set_x_ticks(ticks, labels);
    auto [xir, yir] = series(ir, [](const LuxPoint& p) { return p.median_rmse_mm; });
    auto [xmr, ymr] = series(mag, [](const LuxPoint& p) { return p.median_rmse_mm; });
    bottom.line(xmr, ymr, render::palette::blue, "magnetic");
    bottom.line(xir, yir, render::palette::orange, "IR (over what was run)");
    bottom.axes("spotlight illuminance (lux)", "median RMSE (mm)", "(b) Tracking error");
    bottom.legend(render::Corner::top_left);
  });

  std::string md = "# Light study: where does each modality break?\n\n";
  md += fmt("The paper's run with the spotlight at 100 to 100,000 lux, %.0f seeds a point.\n\n", a.seeds);
  md += "| lux | IR completion | IR median RMSE (mm) | magnetic completion | magnetic median RMSE (mm) |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < lux.size(); ++i) {
    md += "| " + fmt("%.0f", lux[i]) + " | " + fmt("%.0f %%", 100 * ir[i].completion) + " | " + fmt("%.2f", ir[i].median_rmse_mm) +
          " | " + fmt("%.0f %%", 100 * mag[i].completion) + " | " + fmt("%.2f", mag[i].median_rmse_mm) + " |\n";
  }
  double mag_lo = 1e9, mag_hi = -1e9;
  for (const auto& p : mag) mag_lo = std::min(mag_lo, p.median_rmse_mm), mag_hi = std::max(mag_hi, p.median_rmse_mm);
  md += "\n";
  md += ir_half > 0 ? fmt("IR completion falls below 50 %% at about %.0f lux (log-interpolated).\n", ir_half)
                    : std::string("IR completion never falls below 50 % over this range.\n");
  md += mag_half > 0 ? fmt("Magnetic completion falls below 50 %% at about %.0f lux.\n", mag_half)
                     : fmt("Magnetic completion stays above 50 %% everywhere; its median RMSE spans %.2f", mag_lo) +
                           fmt("-%.2f mm: the light has no path into the Hall sensors.\n", mag_hi);
  write_file_atomically(dir + "/summary.md", md);
  std::printf("%s", md.c_str());
  return 0;
}

}  // namespace

void add_studies_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<StudiesArgs>();
  CLI::App* c = app.add_subcommand("studies", "Studies beyond the paper (so far: the light study)");
  c->add_option("--scenarios", a->scenarios, "folder with paper-magnetic.json and paper-ir.json")->capture_default_str();
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  c->add_option("--seeds", a->seeds, "seeds per point")->check(CLI::Range(1, 10000))->capture_default_str();
  c->add_option("--jobs,-j", a->jobs, "worker threads")->check(CLI::Range(1, 256))->capture_default_str();
  c->callback([&action, a] { action = [a] { return run_studies(*a); }; });
}

}  // namespace magnav::cli
