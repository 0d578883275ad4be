#include "experiments/studies.hpp"

#include <algorithm>
#include <cmath>

#include "core/format.hpp"
#include "core/stats.hpp"
#include "experiments/scoring.hpp"
#include "experiments/sweep.hpp"
#include "experiments/tuning.hpp"
#include "sim/scenario.hpp"

namespace magnav::experiments {

namespace {

constexpr const char* kCompletion = "completion";
enum Color { C0_blue, C1_orange, C2_green, C3_red, C4_purple };

using Edit = std::function<void(sim::ScenarioSpec&)>;

// Sets fields of the base scenario before the sweep ("environment.light_zones_enabled").
Edit set(std::vector<std::pair<std::string, nlohmann::json>> fields) {
  return [fields](sim::ScenarioSpec& sc) {
    for (const auto& [path, value] : fields) sim::set_scenario_value(sc, path, value, {"studies", path});
  };
}

// A curve: the scenario swept over `path` at `xs`, `o.seeds` seeds a point; per x the
// completion rate and the median of each metric over the runs that have it.
StudyCurve study_curve(const std::string& name, int color, const std::string& scenario, const std::string& path,
                       const std::vector<double>& xs, const Edit& base, const std::vector<Metric>& metrics,
                       const StudyOptions& o, const std::string& cache) {
  sim::ScenarioSpec sc = sim::load_scenario_spec_file(scenario);
  if (base) base(sc);
  sim::compile_scenario(sc);  // the base's edits must hold together
  std::vector<uint64_t> seeds;
  for (int s = 1; s <= o.seeds; ++s) seeds.push_back(static_cast<uint64_t>(s));
  GridAxis axis{path, {}};
  for (double x : xs) axis.values.emplace_back(x);
  const SweepSpec spec = make_sweep(name, std::move(sc), seeds, {axis}, "studies");
  const auto runs = expand_sweep(spec);
  SweepControl control;
  control.cache_dir = cache;
  const SweepOutcome outcome = run_sweep(
      spec, runs, o.jobs,
      [&](std::size_t d, std::size_t t) {
        if (o.log && (d == t || d % std::max<std::size_t>(1, t / 4) == 0))
          o.log(format("studies: %s: %zu/%zu runs", name.c_str(), d, t));
      },
      control);
  StudyCurve c{name, color, xs, {}};
  for (std::size_t i = 0; i < xs.size(); ++i) {
    double done = 0;
    std::map<Metric, std::vector<double>> values;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (runs[k].point != i) continue;
      const ScoredRun& r = *outcome.results[k];
      done += r.metrics.status == RunStatus::completed;
      for (Metric m : metrics) {
        if (const auto v = metric_value(r, m)) values[m].push_back(*v);
      }
    }
    c.series[kCompletion].push_back(done / o.seeds);
    for (Metric m : metrics) c.series[metric_path(m)].push_back(median_of(values[m]));
  }
  return c;
}

std::string study_table(const std::string& xname, const std::vector<StudyCurve>& curves,
                        const std::vector<StudyPanel>& panels) {
  std::string md = "| " + xname + " |";
  std::string rule = "|---|";
  for (const StudyCurve& c : curves) {
    for (const StudyPanel& p : panels) {
      md += " " + c.name + ": " + p.label + " |";
      rule += "---|";
    }
  }
  md += "\n" + rule + "\n";
  for (std::size_t i = 0; i < curves.front().x.size(); ++i) {
    md += "| " + format("%g", curves.front().x[i]) + " |";
    for (const StudyCurve& c : curves) {
      for (const StudyPanel& p : panels) {
        const double v = c.series.at(p.series)[i];
        md += " " + (p.series == kCompletion ? format("%.0f %%", 100 * v) : format("%.2f", v)) + " |";
      }
    }
    md += "\n";
  }
  return md;
}

}  // namespace

double half_completion_x(const StudyCurve& c, bool log_x) {
  const std::vector<double>& done = c.series.at(kCompletion);
  for (std::size_t i = 1; i < c.x.size(); ++i) {
    if (done[i - 1] >= 0.5 && done[i] < 0.5) {
      const double a = log_x ? std::log10(c.x[i - 1]) : c.x[i - 1], b = log_x ? std::log10(c.x[i]) : c.x[i];
      const double f = (done[i - 1] - 0.5) / (done[i - 1] - done[i]);
      return log_x ? std::pow(10.0, a + f * (b - a)) : a + f * (b - a);
    }
  }
  return -1;
}

StudyResult light_study(const StudyOptions& o) {
  std::vector<double> lux;
  for (int k = 0; k <= 15; ++k) lux.push_back(std::round(100.0 * std::pow(10.0, k / 5.0)));  // 100 .. 100,000
  const std::string dir = o.out + "/lux", path = "environment.light_zone_lux";
  const std::vector<Metric> metrics = {Metric::overall_rmse_mm};
  StudyResult s;
  s.folder = "lux";
  s.curves = {study_curve("IR", C1_orange, o.scenarios + "/paper-ir.json", path, lux, {}, metrics, o, dir + "/runs-ir"),
              study_curve("magnetic", C0_blue, o.scenarios + "/paper-magnetic.json", path, lux, {}, metrics, o,
                          dir + "/runs-magnetic")};
  s.panels = {{kCompletion, "completion"}, {metric_path(Metric::overall_rmse_mm), "median RMSE (mm)"}};
  const double ir_half = half_completion_x(s.curves[0], true), mag_half = half_completion_x(s.curves[1], true);
  const auto& mr = s.curves[1].series[metric_path(Metric::overall_rmse_mm)];
  std::string md = "# Light study: where does each modality break?\n\n";
  md += format("The paper's runs with the spotlight at 100 to 100,000 lux, %d seeds a point.\n\n", o.seeds);
  md += study_table("lux", s.curves, s.panels) + "\n";
  md += ir_half > 0 ? format("IR completion falls below 50 %% at about %.0f lux (log-interpolated).\n", ir_half)
                    : std::string("IR completion never falls below 50 % over this range.\n");
  md += mag_half > 0 ? format("Magnetic completion falls below 50 %% at about %.0f lux.\n", mag_half)
                     : format("Magnetic completion stays above 50 %% everywhere; its median RMSE spans %.2f",
                              *std::min_element(mr.begin(), mr.end())) +
                           format("-%.2f mm: the light has no path into the Hall sensors.\n",
                                  *std::max_element(mr.begin(), mr.end()));
  s.summary_md = md;
  s.title = format("Light study: %d seeds a point", o.seeds);
  s.x_label = "spotlight illuminance (lux)";
  s.log_x = true;
  return s;
}

StudyResult speed_study(const StudyOptions& o) {
  const std::vector<double> speeds = {50, 100, 140, 200, 250, 300, 350, 400};
  const std::string dir = o.out + "/speed", path = "robot.firmware.balance.cruise_speed_mm_s";
  // Lights off: the corners, not the spotlight, are what this study asks about.
  const Edit dark = set({{"environment.light_zones_enabled", false}});
  const std::vector<Metric> metrics = {Metric::turn90_max_abs_mm, Metric::overall_rmse_mm, Metric::pitch_std_deg};
  StudyResult s;
  s.folder = "speed";
  s.curves = {
      study_curve("IR", C1_orange, o.scenarios + "/paper-ir.json", path, speeds, dark, metrics, o, dir + "/runs-ir"),
      study_curve("magnetic", C0_blue, o.scenarios + "/paper-magnetic.json", path, speeds, dark, metrics, o,
                  dir + "/runs-magnetic")};
  s.panels = {{kCompletion, "completion"},
              {metric_path(Metric::turn90_max_abs_mm), "90° turn max (mm)"},
              {metric_path(Metric::pitch_std_deg), "pitch std (deg)"}};
  std::string md = "# Speed study: where does each modality first fail the corners?\n\n";
  md += format("The paper's track with the spotlight off, cruise speed 50 to 400 mm/s, %d seeds a point.\n\n", o.seeds);
  md += study_table("mm/s", s.curves, s.panels) + "\n";
  for (const StudyCurve& c : s.curves) {
    const double v = half_completion_x(c, false);
    md += v > 0 ? c.name + format(" completion falls below 50 %% at about %.0f mm/s.\n", v)
                : c.name + " completes in at least half the runs up to 400 mm/s.\n";
  }
  s.summary_md = md;
  s.title = format("Speed study (lights off): %d seeds a point", o.seeds);
  s.x_label = "cruise speed (mm/s)";
  return s;
}

StudyResult scheduling_study(const StudyOptions& o) {
  const std::vector<double> nav_us = {500, 1000, 2000, 4000, 8000, 12000, 15000};
  const std::string dir = o.out + "/scheduling", path = "robot.scheduler.nav_exec_override_us";
  const auto cores = [](bool dual) { return set({{"robot.scheduler.dual_core", dual}}); };
  const std::vector<Metric> metrics = {Metric::balance_jitter_us, Metric::pitch_std_deg, Metric::overall_rmse_mm};
  const std::string sc = o.scenarios + "/paper-magnetic.json";
  StudyResult s;
  s.folder = "scheduling";
  s.curves = {study_curve("dual core", C0_blue, sc, path, nav_us, cores(true), metrics, o, dir + "/runs-dual"),
              study_curve("single core", C3_red, sc, path, nav_us, cores(false), metrics, o, dir + "/runs-single")};
  s.panels = {{metric_path(Metric::balance_jitter_us), "balance jitter (µs)"},
              {metric_path(Metric::pitch_std_deg), "pitch std (deg)"},
              {metric_path(Metric::overall_rmse_mm), "RMSE (mm)"}};
  std::string md = "# Scheduling study: what does the dual-core split buy?\n\n";
  md += format(
      "The paper's magnetic run with the navigation task taking 0.5 to 15 ms (ADC oversampling), %d seeds a point.\n\n",
      o.seeds);
  md += study_table("nav µs", s.curves, s.panels) + "\n";
  md +=
      "The balance period's worst jitter follows the navigation time on one core and stays at interrupt latency on "
      "two.\n";
  s.summary_md = md;
  s.title = format("Scheduling study: %d seeds a point", o.seeds);
  s.x_label = "navigation task time (µs)";
  return s;
}

StudyResult air_gap_study(const StudyOptions& o) {
  // Gap = mount height above the floor - strip thickness (2 mm): 2 ... 20 mm.
  const std::vector<double> gaps = {2, 3, 4, 5, 6, 8, 10, 12, 15, 20};
  std::vector<double> heights;
  for (double g : gaps) heights.push_back(g + 2.0);
  const std::string dir = o.out + "/air-gap", path = "robot.geometry.mount_height_mm";
  const std::string sc = o.scenarios + "/paper-magnetic.json";
  const auto strip = [](double w, bool raw) {
    std::vector<std::pair<std::string, nlohmann::json>> fields = {{"environment.strip.width_mm", w}};
    if (raw) fields.push_back({"robot.firmware.hall.mode", "raw"});
    return set(fields);
  };
  const std::vector<Metric> metrics = {Metric::overall_rmse_mm, Metric::turn90_max_abs_mm};
  StudyResult s;
  s.folder = "air-gap";
  s.curves = {
      study_curve("10 mm strip", C2_green, sc, path, heights, strip(10, false), metrics, o, dir + "/runs-w10"),
      study_curve("15 mm strip", C0_blue, sc, path, heights, strip(15, false), metrics, o, dir + "/runs-w15"),
      study_curve("25 mm strip", C4_purple, sc, path, heights, strip(25, false), metrics, o, dir + "/runs-w25"),
      study_curve("15 mm, raw formula", C3_red, sc, path, heights, strip(15, true), metrics, o, dir + "/runs-raw")};
  for (StudyCurve& c : s.curves) c.x = gaps;  // report against the gap, not the mounting height
  s.panels = {{kCompletion, "completion"},
              {metric_path(Metric::overall_rmse_mm), "median RMSE (mm)"},
              {metric_path(Metric::turn90_max_abs_mm), "90° turn max (mm)"}};
  std::string md = "# Air-gap study: how far can the Hall array sit from the strip?\n\n";
  md += format(
      "The paper's magnetic run with the air gap 2 to 20 mm (the paper: 5 mm), strips 10, 15 and 25 mm wide, "
      "the calibrated estimator and the formula as printed; %d seeds a point.\n\n",
      o.seeds);
  md += study_table("gap mm", s.curves, s.panels) + "\n";
  for (const StudyCurve& c : s.curves) {
    const double g = half_completion_x(c, false);
    md += g > 0 ? c.name + format(": completion falls below 50 %% at a gap of about %.1f mm.\n", g)
                : c.name + (c.series.at(kCompletion).front() < 0.5
                                ? ": fails even at 2 mm.\n"
                                : ": completes in at least half the runs up to 20 mm.\n");
  }
  s.summary_md = md;
  s.title = format("Air-gap study: %d seeds a point", o.seeds);
  s.x_label = "air gap (mm)";
  return s;
}

// Auto-tuned steering: the paper's fixed gains against Nelder–Mead-tuned fixed gains and a
// tuned error-scheduled kp, trained on a few seeds, judged on held-out seeds and a second track.
StudyResult tune_study(const StudyOptions& o) {
  const std::string sc = o.scenarios + "/paper-magnetic.json";
  const std::string kp = "robot.firmware.steering.kp_mm_s_per_mm=4:150",
                    kd = "robot.firmware.steering.kd_mm_s_per_mm_per_s=0:6";
  struct Variant {
    std::string name, folder;
    std::vector<std::string> params, sets;
    int evaluations;
    int color;
  };
  const std::vector<Variant> variants = {{"fixed gains", "fixed", {kp, kd}, {}, 40, C0_blue},
                                         {"error-scheduled kp",
                                          "scheduled",
                                          {kp, "robot.firmware.steering.kp_far_mm_s_per_mm=4:150", kd},
                                          {"robot.firmware.steering.schedule=error"},
                                          50,
                                          C4_purple}};
  StudyResult s;
  s.folder = "tune";
  std::string md = "# Auto-tuned steering: the paper's gains against tuned ones\n\n";
  {
    const sim::Scenario paper_sc = sim::load_scenario_file(sc);
    const auto& st = paper_sc.spec.robot.firmware.steering;
    md += format(
        "The paper's magnetic run; the start of each search is the paper robot's steering (kp %g, kd %g, fixed). ",
        st.kp_mm_s_per_mm, st.kd_mm_s_per_mm_per_s);
  }
  md +=
      "Training and held-out seeds are disjoint; the second track is the figure-eight (smooth loops, no corners).\n\n";
  std::vector<TuneResult> results;
  for (const Variant& v : variants) {
    TuneSpec t = tune_spec_from(sc, v.params, v.sets);
    t.objective = Objective::iae;
    const int train = std::min(4, std::max(2, o.seeds / 6));
    for (int k = 1; k <= train; ++k) t.train_seeds.push_back(static_cast<uint64_t>(k));
    for (int k = 0; k < o.seeds; ++k) t.held_out_seeds.push_back(static_cast<uint64_t>(1001 + k));
    t.second_track = o.scenarios + "/tracks/figure-eight.json";
    t.evaluations = v.evaluations;
    t.jobs = o.jobs;
    const TuneResult r = run_tune(t, [&](int k, double, double best) {
      if (o.log && k % 10 == 0)
        o.log(format("studies: tune %s: evaluation %d, best IAE %.3g", v.name.c_str(), k, best));
    });
    s.files[v.folder + "/tune.json"] = tune_to_json(t, r).dump(2) + "\n";
    s.files[v.folder + "/tuned-patch.json"] = tuned_patch(t, r).dump(2) + "\n";
    md += "## " + v.name + "\n\n" + tune_summary_md(t, r) + "\n";
    StudyCurve c{v.name, v.color, {}, {}};
    double best = INFINITY;
    for (std::size_t k = 0; k < r.search.history.size(); ++k) {
      best = std::min(best, r.search.history[k].f);
      c.x.push_back(static_cast<double>(k + 1));
      c.series["best"].push_back(best);
      c.series["f"].push_back(r.search.history[k].f);
      c.series[kCompletion].push_back(NAN);
    }
    s.curves.push_back(std::move(c));
    results.push_back(r);
  }
  // checks: 0 training, 1 held-out paper track, 2 held-out figure-eight.
  const auto change = [&](std::size_t check) {
    return 100.0 * (results[1].checks[check].objective_tuned / results[0].checks[check].objective_tuned - 1.0);
  };
  md += format(
      "Scheduled against tuned fixed gains, held-out IAE: %+.1f %% on the paper track, %+.1f %% on the figure-eight.\n",
      change(1), change(2));
  bool generalises = true;
  for (const TuneResult& r : results) {
    for (std::size_t k = 1; k < r.checks.size(); ++k)
      generalises = generalises && r.checks[k].objective_tuned < r.checks[k].objective_start;
  }
  md += generalises
            ? "Both tunings beat the paper gains on the held-out seeds and on the second track: what they found is "
              "not an artefact of the training runs.\n"
            : "At least one tuning does not beat the paper gains on held-out runs (see the tables): it overfits.\n";
  if (change(1) < 0 && change(2) > change(1)) {
    md +=
        "The schedule's extra stiffness at large error pays where the error grows large, at the paper track's sharp "
        "corners, and less or not at all on the figure-eight's smooth loops.\n";
  }
  s.panels = {{"best", "best IAE so far (mm·s)"}, {"f", "candidate IAE (mm·s)"}};
  s.summary_md = md;
  s.title = "Steering auto-tuning (Nelder–Mead, IAE)";
  s.x_label = "evaluation";
  return s;
}

}  // namespace magnav::experiments
