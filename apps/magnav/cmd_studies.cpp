// magnav studies: questions the paper leaves open, each a sweep over one scenario field,
// a figure and a Markdown summary. Light (where does each modality break as the spotlight
// brightens?), air gap (how far can the array sit from the strip, with which strip and
// estimator?), speed (where does each first fail the corners?) and scheduling (what does
// the dual-core split buy as navigation grows slower?).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/format.hpp"
#include "apps/magnav/commands.hpp"
#include "apps/magnav/run_scoring.hpp"
#include "apps/magnav/tuning.hpp"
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

// One curve of a study: per x, the completion rate and the median of each metric.
struct Curve {
  std::string name;
  render::Rgb color;
  std::vector<double> x, completion;
  std::map<std::string, std::vector<double>> median;
};

Curve study_curve(const std::string& name, render::Rgb color, const std::string& scenario, const std::string& path,
                  const std::vector<double>& xs, const std::function<void(nlohmann::json&)>& base,
                  const std::vector<std::string>& metrics, const StudiesArgs& a, const std::string& cache) {
  sim::SweepSpec spec;
  spec.name = name;
  spec.scenario_source = scenario;
  spec.scenario = sim::resolve_scenario_file(scenario);
  if (base) base(spec.scenario);
  for (int s = 1; s <= a.seeds; ++s) spec.seeds.push_back(static_cast<uint64_t>(s));
  sim::GridAxis axis{path, {}};
  for (double x : xs) axis.values.emplace_back(x);
  spec.grid.push_back(axis);
  spec.columns = metrics;
  const auto runs = sim::expand_sweep(spec);
  sim::SweepControl control;
  control.cache_dir = cache;
  const auto outcome = sim::run_sweep(
      spec, runs, a.jobs, [](const sim::Scenario& sc, const sim::RunResult& r) { return score_run(r, sc, "(study)").metrics; },
      [&](std::size_t d, std::size_t t) {
        if (d == t || d % std::max<std::size_t>(1, t / 4) == 0) std::fprintf(stderr, "studies: %s: %zu/%zu runs\n", name.c_str(), d, t);
      },
      control);
  Curve c{name, color, xs, {}, {}};
  for (double x : xs) {
    double done = 0;
    std::map<std::string, std::vector<double>> values;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (runs[k].grid_values[0].get<double>() != x) continue;
      const nlohmann::json& m = outcome.results[k];
      done += m["status"] == "completed";
      for (const std::string& p : metrics) {
        if (const nlohmann::json* v = json_at(m, p); v && v->is_number()) values[p].push_back(v->get<double>());
      }
    }
    c.completion.push_back(done / a.seeds);
    for (const std::string& p : metrics) c.median[p].push_back(median_of(values[p]));
  }
  return c;
}

// First x at which completion falls through 50 %, interpolated (in log10 x if asked); < 0: never.
double half_completion(const Curve& c, bool log_x) {
  for (std::size_t i = 1; i < c.x.size(); ++i) {
    if (c.completion[i - 1] >= 0.5 && c.completion[i] < 0.5) {
      const double a = log_x ? std::log10(c.x[i - 1]) : c.x[i - 1], b = log_x ? std::log10(c.x[i]) : c.x[i];
      const double f = (c.completion[i - 1] - 0.5) / (c.completion[i - 1] - c.completion[i]);
      return log_x ? std::pow(10.0, a + f * (b - a)) : a + f * (b - a);
    }
  }
  return -1;
}

struct Panel {
  std::string metric;  // "completion" or a metric path
  std::string label;
};

void draw_study(render::Canvas& c, const std::string& title, const std::string& xlabel, bool log_x,
                const std::vector<Curve>& curves, const std::vector<Panel>& panels) {
  const auto st = render::PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), left = st.font_px * 4.6, right = st.font_px * 2.4;
  const double gap = st.font_px * 3.6, top0 = st.font_px * 2.6;
  const double ph = (H - top0 - st.font_px * 3.4 - gap * static_cast<double>(panels.size() - 1)) / static_cast<double>(panels.size());
  c.text({st.font_px * 0.5, st.font_px * 1.3}, title, st.font_px, render::palette::black, render::Align::left, false, true);
  const auto tx = [&](double x) { return log_x ? std::log10(x) : x; };
  for (std::size_t i = 0; i < panels.size(); ++i) {
    render::Plot p(c, {left, top0 + static_cast<double>(i) * (ph + gap), W - left - right, ph}, st);
    double lo = 1e18, hi = -1e18;
    for (const Curve& cv : curves) {
      const auto& ys = panels[i].metric == "completion" ? cv.completion : cv.median.at(panels[i].metric);
      for (double y : ys) {
        if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
      }
    }
    if (panels[i].metric == "completion") lo = 0, hi = 1;
    if (!(hi > lo)) hi = lo + 1;
    const double pad = (hi - lo) * 0.08;
    double x0 = 1e300, x1 = -1e300;
    for (const Curve& cv : curves) x0 = std::min(x0, tx(cv.x.front())), x1 = std::max(x1, tx(cv.x.back()));
    p.set_limits(x0, x1, std::min(0.0, lo - pad), hi + pad);
    if (log_x) {
      std::vector<double> ticks;
      std::vector<std::string> labels;
      for (int d = static_cast<int>(std::ceil(x0)); d <= static_cast<int>(std::floor(x1)); ++d) {
        ticks.push_back(d);
        std::string s = format("%.0f", std::pow(10.0, d));
        for (int k = static_cast<int>(s.size()) - 3; k > 0; k -= 3) s.insert(static_cast<std::size_t>(k), ",");
        labels.push_back(s);
      }
      p.set_x_ticks(ticks, labels);
    }
    for (const Curve& cv : curves) {
      std::vector<double> xs;
      for (double x : cv.x) xs.push_back(tx(x));
      p.line(xs, panels[i].metric == "completion" ? cv.completion : cv.median.at(panels[i].metric), cv.color, cv.name);
    }
    p.axes(i + 1 == panels.size() ? xlabel : "", panels[i].label);
    if (i == 0) p.legend(render::Corner::bottom_left);
  }
}

std::string study_table(const std::string& xname, const std::vector<Curve>& curves, const std::vector<Panel>& panels) {
  std::string md = "| " + xname + " |";
  std::string rule = "|---|";
  for (const Curve& c : curves) {
    for (const Panel& p : panels) {
      md += " " + c.name + ": " + p.label + " |";
      rule += "---|";
    }
  }
  md += "\n" + rule + "\n";
  for (std::size_t i = 0; i < curves.front().x.size(); ++i) {
    md += "| " + format("%g", curves.front().x[i]) + " |";
    for (const Curve& c : curves) {
      for (const Panel& p : panels) {
        const double v = p.metric == "completion" ? c.completion[i] : c.median.at(p.metric)[i];
        md += " " + (p.metric == "completion" ? format("%.0f %%", 100 * v) : format("%.2f", v)) + " |";
      }
    }
    md += "\n";
  }
  return md;
}

void write_study(const std::string& dir, const std::string& name, const std::string& md,
                 const std::function<void(render::Canvas&)>& draw) {
  static auto font = render::Font::load_default();
  render::write_figure(dir, name, 1050, 1300, font, draw);
  write_file_atomically(dir + "/summary.md", md);
  std::printf("%s\n", md.c_str());
}

void light_study(const StudiesArgs& a) {
  std::vector<double> lux;
  for (int k = 0; k <= 15; ++k) lux.push_back(std::round(100.0 * std::pow(10.0, k / 5.0)));  // 100 .. 100,000
  const std::string dir = a.out + "/lux", path = "environment.light_zone_lux";
  const std::vector<std::string> metrics = {"overall.rmse_mm"};
  std::vector<Curve> curves = {
      study_curve("IR", render::palette::orange, a.scenarios + "/paper-ir.json", path, lux, {}, metrics, a, dir + "/runs-ir"),
      study_curve("magnetic", render::palette::blue, a.scenarios + "/paper-magnetic.json", path, lux, {}, metrics, a,
                  dir + "/runs-magnetic")};
  const std::vector<Panel> panels = {{"completion", "completion"}, {"overall.rmse_mm", "median RMSE (mm)"}};
  const double ir_half = half_completion(curves[0], true), mag_half = half_completion(curves[1], true);
  const auto& mr = curves[1].median["overall.rmse_mm"];
  std::string md = "# Light study: where does each modality break?\n\n";
  md += format("The paper's runs with the spotlight at 100 to 100,000 lux, %d seeds a point.\n\n", a.seeds);
  md += study_table("lux", curves, panels) + "\n";
  md += ir_half > 0 ? format("IR completion falls below 50 %% at about %.0f lux (log-interpolated).\n", ir_half)
                    : std::string("IR completion never falls below 50 % over this range.\n");
  md += mag_half > 0 ? format("Magnetic completion falls below 50 %% at about %.0f lux.\n", mag_half)
                     : format("Magnetic completion stays above 50 %% everywhere; its median RMSE spans %.2f",
                           *std::min_element(mr.begin(), mr.end())) +
                           format("-%.2f mm: the light has no path into the Hall sensors.\n", *std::max_element(mr.begin(), mr.end()));
  write_study(dir, "lux", md, [&](render::Canvas& c) {
    draw_study(c, format("Light study: %d seeds a point", a.seeds), "spotlight illuminance (lux)", true, curves, panels);
  });
}

void speed_study(const StudiesArgs& a) {
  const std::vector<double> speeds = {50, 100, 140, 200, 250, 300, 350, 400};
  const std::string dir = a.out + "/speed", path = "robot.firmware.balance.cruise_speed_mm_s";
  // Lights off: the corners, not the spotlight, are what this study asks about.
  auto dark = [](nlohmann::json& d) { d["environment"]["light_zones_enabled"] = false; };
  const std::vector<std::string> metrics = {"by_kind.turn90.max_abs_mm", "overall.rmse_mm", "pitch.std_deg"};
  std::vector<Curve> curves = {
      study_curve("IR", render::palette::orange, a.scenarios + "/paper-ir.json", path, speeds, dark, metrics, a, dir + "/runs-ir"),
      study_curve("magnetic", render::palette::blue, a.scenarios + "/paper-magnetic.json", path, speeds, dark, metrics, a,
                  dir + "/runs-magnetic")};
  const std::vector<Panel> panels = {{"completion", "completion"},
                                     {"by_kind.turn90.max_abs_mm", "90° turn max (mm)"},
                                     {"pitch.std_deg", "pitch std (deg)"}};
  std::string md = "# Speed study: where does each modality first fail the corners?\n\n";
  md += format("The paper's track with the spotlight off, cruise speed 50 to 400 mm/s, %d seeds a point.\n\n", a.seeds);
  md += study_table("mm/s", curves, panels) + "\n";
  for (const Curve& c : curves) {
    const double v = half_completion(c, false);
    md += v > 0 ? c.name + format(" completion falls below 50 %% at about %.0f mm/s.\n", v)
                : c.name + " completes in at least half the runs up to 400 mm/s.\n";
  }
  write_study(dir, "speed", md, [&](render::Canvas& c) {
    draw_study(c, format("Speed study (lights off): %d seeds a point", a.seeds), "cruise speed (mm/s)", false, curves, panels);
  });
}

void scheduling_study(const StudiesArgs& a) {
  const std::vector<double> nav_us = {500, 1000, 2000, 4000, 8000, 12000, 15000};
  const std::string dir = a.out + "/scheduling", path = "robot.scheduler.nav_exec_override_us";
  auto cores = [](bool dual) { return [dual](nlohmann::json& d) { d["robot"]["scheduler"]["dual_core"] = dual; }; };
  const std::vector<std::string> metrics = {"simulation.max_balance_period_jitter_us", "pitch.std_deg", "overall.rmse_mm"};
  const std::string sc = a.scenarios + "/paper-magnetic.json";
  std::vector<Curve> curves = {
      study_curve("dual core", render::palette::blue, sc, path, nav_us, cores(true), metrics, a, dir + "/runs-dual"),
      study_curve("single core", render::palette::red, sc, path, nav_us, cores(false), metrics, a, dir + "/runs-single")};
  const std::vector<Panel> panels = {{"simulation.max_balance_period_jitter_us", "balance jitter (µs)"},
                                     {"pitch.std_deg", "pitch std (deg)"},
                                     {"overall.rmse_mm", "RMSE (mm)"}};
  std::string md = "# Scheduling study: what does the dual-core split buy?\n\n";
  md += format("The paper's magnetic run with the navigation task taking 0.5 to 15 ms (ADC oversampling), %d seeds a point.\n\n", a.seeds);
  md += study_table("nav µs", curves, panels) + "\n";
  md += "The balance period's worst jitter follows the navigation time on one core and stays at interrupt latency on two.\n";
  write_study(dir, "scheduling", md, [&](render::Canvas& c) {
    draw_study(c, format("Scheduling study: %d seeds a point", a.seeds), "navigation task time (µs)", false, curves, panels);
  });
}

void air_gap_study(const StudiesArgs& a) {
  // Gap = mount height above the floor - strip thickness (2 mm): 2 ... 20 mm.
  const std::vector<double> gaps = {2, 3, 4, 5, 6, 8, 10, 12, 15, 20};
  std::vector<double> heights;
  for (double g : gaps) heights.push_back(g + 2.0);
  const std::string dir = a.out + "/air-gap", path = "robot.geometry.mount_height_mm";
  const std::string sc = a.scenarios + "/paper-magnetic.json";
  auto strip = [](double w, bool raw) {
    return [w, raw](nlohmann::json& d) {
      d["environment"]["strip"]["width_mm"] = w;
      if (raw) d["robot"]["firmware"]["hall"]["mode"] = "raw";
    };
  };
  const std::vector<std::string> metrics = {"overall.rmse_mm", "by_kind.turn90.max_abs_mm"};
  std::vector<Curve> curves = {
      study_curve("10 mm strip", render::palette::green, sc, path, heights, strip(10, false), metrics, a, dir + "/runs-w10"),
      study_curve("15 mm strip", render::palette::blue, sc, path, heights, strip(15, false), metrics, a, dir + "/runs-w15"),
      study_curve("25 mm strip", render::palette::purple, sc, path, heights, strip(25, false), metrics, a, dir + "/runs-w25"),
      study_curve("15 mm, raw formula", render::palette::red, sc, path, heights, strip(15, true), metrics, a, dir + "/runs-raw")};
  for (Curve& c : curves) c.x = gaps;  // report against the gap, not the mounting height
  const std::vector<Panel> panels = {{"completion", "completion"},
                                     {"overall.rmse_mm", "median RMSE (mm)"},
                                     {"by_kind.turn90.max_abs_mm", "90° turn max (mm)"}};
  std::string md = "# Air-gap study: how far can the Hall array sit from the strip?\n\n";
  md += format("The paper's magnetic run with the air gap 2 to 20 mm (the paper: 5 mm), strips 10, 15 and 25 mm wide, "
            "the calibrated estimator and the formula as printed; %d seeds a point.\n\n", a.seeds);
  md += study_table("gap mm", curves, panels) + "\n";
  for (const Curve& c : curves) {
    const double g = half_completion(c, false);
    md += g > 0 ? c.name + format(": completion falls below 50 %% at a gap of about %.1f mm.\n", g)
                : c.name + (c.completion.front() < 0.5 ? ": fails even at 2 mm.\n" : ": completes in at least half the runs up to 20 mm.\n");
  }
  write_study(dir, "air-gap", md, [&](render::Canvas& c) {
    draw_study(c, format("Air-gap study: %d seeds a point", a.seeds), "air gap (mm)", false, curves, panels);
  });
}

// Auto-tuned steering: the paper's fixed gains against Nelder–Mead-tuned fixed gains and a
// tuned error-scheduled kp, trained on a few seeds, judged on held-out seeds and a second track.
void tune_study(const StudiesArgs& a) {
  const std::string dir = a.out + "/tune", sc = a.scenarios + "/paper-magnetic.json";
  const std::string kp = "robot.firmware.steering.kp_mm_s_per_mm=4:150", kd = "robot.firmware.steering.kd_mm_s_per_mm_per_s=0:6";
  struct Variant {
    std::string name, folder;
    std::vector<std::string> params, sets;
    int evaluations;
    render::Rgb color;
  };
  const std::vector<Variant> variants = {
      {"fixed gains", "fixed", {kp, kd}, {}, 40, render::palette::blue},
      {"error-scheduled kp", "scheduled", {kp, "robot.firmware.steering.kp_far_mm_s_per_mm=4:150", kd},
       {"robot.firmware.steering.schedule=error"}, 50, render::palette::purple}};
  std::string md = "# Auto-tuned steering: the paper's gains against tuned ones\n\n";
  md += "The paper's magnetic run; the start of each search is the paper robot's steering (kp 16, kd 2, fixed). "
        "Training and held-out seeds are disjoint; the second track is the figure-eight (smooth loops, no corners).\n\n";
  std::vector<Curve> curves;
  std::vector<TuneResult> results;
  for (const Variant& v : variants) {
    TuneSpec s = tune_spec_from(sc, v.params, v.sets);
    s.objective = "iae";
    const int train = std::min(4, std::max(2, a.seeds / 6));
    for (int k = 1; k <= train; ++k) s.train_seeds.push_back(static_cast<uint64_t>(k));
    for (int k = 0; k < a.seeds; ++k) s.held_out_seeds.push_back(static_cast<uint64_t>(1001 + k));
    s.second_track = a.scenarios + "/tracks/figure-eight.json";
    s.evaluations = v.evaluations;
    s.jobs = a.jobs;
    const TuneResult r = run_tune(s, [&](int k, double, double best) {
      if (k % 10 == 0) std::fprintf(stderr, "studies: tune %s: evaluation %d, best IAE %.3g\n", v.name.c_str(), k, best);
    });
    write_file_atomically(dir + "/" + v.folder + "/tune.json", tune_to_json(s, r).dump(2) + "\n");
    write_file_atomically(dir + "/" + v.folder + "/tuned-patch.json", tuned_patch(s, r).dump(2) + "\n");
    md += "## " + v.name + "\n\n" + tune_summary_md(s, r) + "\n";
    Curve c{v.name, v.color, {}, {}, {}};
    double best = INFINITY;
    for (std::size_t k = 0; k < r.search.history.size(); ++k) {
      best = std::min(best, r.search.history[k].f);
      c.x.push_back(static_cast<double>(k + 1));
      c.median["best"].push_back(best);
      c.median["f"].push_back(r.search.history[k].f);
      c.completion.push_back(NAN);
    }
    curves.push_back(std::move(c));
    results.push_back(r);
  }
  // checks: 0 training, 1 held-out paper track, 2 held-out figure-eight.
  const auto change = [&](std::size_t check) {
    return 100.0 * (results[1].checks[check].objective_tuned / results[0].checks[check].objective_tuned - 1.0);
  };
  md += format("Scheduled against tuned fixed gains, held-out IAE: %+.1f %% on the paper track, %+.1f %% on the figure-eight.\n",
               change(1), change(2));
  bool generalises = true;
  for (const TuneResult& r : results) {
    for (std::size_t k = 1; k < r.checks.size(); ++k) generalises = generalises && r.checks[k].objective_tuned < r.checks[k].objective_start;
  }
  md += generalises ? "Both tunings beat the paper gains on the held-out seeds and on the second track: what they found is "
                      "not an artefact of the training runs.\n"
                    : "At least one tuning does not beat the paper gains on held-out runs (see the tables): it overfits.\n";
  if (change(1) < 0 && change(2) > change(1)) {
    md += "The schedule's extra stiffness at large error pays where the error grows large, at the paper track's sharp "
          "corners, and less or not at all on the figure-eight's smooth loops.\n";
  }
  const std::vector<Panel> panels = {{"best", "best IAE so far (mm·s)"}, {"f", "candidate IAE (mm·s)"}};
  write_study(dir, "tune", md, [&](render::Canvas& c) {
    draw_study(c, "Steering auto-tuning (Nelder–Mead, IAE)", "evaluation", false, curves, panels);
  });
}

int run_studies(const StudiesArgs& a) {
  light_study(a);
  air_gap_study(a);
  speed_study(a);
  scheduling_study(a);
  tune_study(a);
  return 0;
}

}  // namespace

void add_studies_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<StudiesArgs>();
  CLI::App* c = app.add_subcommand("studies", "Studies beyond the paper: light, air gap, speed, scheduling, auto-tuned steering");
  c->add_option("--scenarios", a->scenarios, "folder with paper-magnetic.json and paper-ir.json")->capture_default_str();
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  c->add_option("--seeds", a->seeds, "seeds per point")->check(CLI::Range(1, 10000))->capture_default_str();
  c->add_option("--jobs,-j", a->jobs, "worker threads")->check(CLI::Range(1, 256))->capture_default_str();
  c->callback([&action, a] { action = [a] { return run_studies(*a); }; });
}

}  // namespace magnav::cli
