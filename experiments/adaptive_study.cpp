// The adaptive-steering study: the paper's fixed steering gains, fixed gains tuned offline
// (magnav tune's Nelder–Mead on the paper run's training seeds), and the firmware's
// speed-scheduled kp (steering.schedule = speed: kp grows with the measured speed from the
// speed the paper's gains were set at), each run on held-out seeds of four cases it was not
// tuned on: a speed step, a heavier robot, the figure-eight and the junction route.
#include <algorithm>
#include <cmath>

#include "core/format.hpp"
#include "core/stats.hpp"
#include "core/track_json.hpp"
#include "experiments/scoring.hpp"
#include "experiments/studies.hpp"
#include "experiments/sweep.hpp"
#include "experiments/tuning.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace magnav::experiments {

namespace {

using Fields = std::vector<std::pair<std::string, nlohmann::json>>;

struct Case {
  std::string name, scenario;
  Fields fields;
};

struct Variant {
  std::string name;
  int color;
  Fields fields;
};

struct Outcome {
  double completion = 0.0, rmse_mm = NAN;  // rmse: the median over completed runs
};

// The scenario file with the case's and the variant's fields set.
sim::ScenarioSpec case_spec(const Case& c, const Variant& v) {
  sim::ScenarioSpec sc = sim::load_scenario_spec_file(c.scenario);
  for (const Fields* f : {&c.fields, &v.fields}) {
    for (const auto& [path, value] : *f) sim::set_scenario_value(sc, path, value, {"studies", path});
  }
  return sc;
}
sim::Scenario case_scenario(const Case& c, const Variant& v) { return sim::compile_scenario(case_spec(c, v)); }

// The case with the variant over `seeds`.
Outcome run_case(const Case& c, const Variant& v, const std::vector<uint64_t>& seeds, const StudyOptions& o,
                 const std::string& cache) {
  const SweepSpec spec = make_sweep(c.name + ", " + v.name, case_spec(c, v), seeds, {}, "studies");
  const auto runs = expand_sweep(spec);
  SweepControl control;
  control.cache_dir = cache;
  const SweepOutcome out = run_sweep(spec, runs, o.jobs, nullptr, control);
  Outcome r;
  std::vector<double> rmse;
  for (const auto& run : out.results) {
    const ScoredRun& s = *run;
    r.completion += s.metrics.status == RunStatus::completed;
    if (s.metrics.status != RunStatus::completed) continue;
    if (const auto x = metric_value(s, Metric::overall_rmse_mm)) rmse.push_back(*x);
  }
  r.completion /= static_cast<double>(runs.size());
  if (!rmse.empty()) r.rmse_mm = median_of(rmse);
  return r;
}

// The speed step (the first case), on the paper run: fields of it and of the schedule.
Case speed_step_case(const std::string& paper, double half_track) {
  return {"speed step to 250 mm/s",
          paper,
          {{"robot.firmware.balance.cruise_step_at_mm", half_track},
           {"robot.firmware.balance.cruise_step_speed_mm_s", 250.0}}};
}
Variant speed_schedule(double cruise) {
  return {"speed-scheduled kp",
          2,
          {{"robot.firmware.steering.schedule", "speed"}, {"robot.firmware.steering.schedule_speed_mm_s", cruise}}};
}

}  // namespace

StudyResult adaptive_gains_study(const StudyOptions& o) {
  const std::string paper = o.scenarios + "/paper-magnetic.json";
  const sim::Scenario base = sim::load_scenario_file(paper);
  const Case step = speed_step_case(paper, base.track.length_mm / 2);
  StudyResult s;
  s.folder = "adaptive-gains";
  std::string md = "# The speed-scheduled steering gain over one run\n\n";
  md += "The paper run with its cruise speed stepped from " +
        format("%g", base.spec.robot.firmware.balance.cruise_speed_mm_s) +
        " to 250 mm/s half way round (seed 2001): the firmware's kp at every telemetry row, the ground speed, and the "
        "true lateral error, for the paper's fixed gains and for the speed schedule.\n\n";
  for (const Variant& v :
       {Variant{"paper gains (fixed)", 0, {}}, speed_schedule(base.spec.robot.firmware.balance.cruise_speed_mm_s)}) {
    sim::Scenario sc = case_scenario(step, v);
    sc.spec.seed = 2001;
    const sim::RunResult run = sim::run_scenario(sc);
    const TelemetryTable& t = run.telemetry;
    const Column<double>& time = *t.column(TelemetryColumn::t_s);
    const Column<double>& odom = *t.column(TelemetryColumn::s_odom_mm);
    const Column<double>& e = *t.column(TelemetryColumn::e_true_mm);
    StudyCurve c{v.name, v.color, {}, {}};
    // Every fifth row (25 ms): the speed as the odometry's change over that interval.
    constexpr std::size_t kEvery = 5;
    float kp_lo = INFINITY, kp_hi = 0.0f;
    for (std::size_t i = kEvery; i < time.size() && i < run.steering_kp.size(); i += kEvery) {
      c.x.push_back(time[i]);
      c.series["kp"].push_back(run.steering_kp[i]);
      c.series["speed"].push_back((odom[i] - odom[i - kEvery]) / (time[i] - time[i - kEvery]));
      c.series["e"].push_back(e[i]);
      c.series["completion"].push_back(NAN);
      kp_lo = std::min(kp_lo, run.steering_kp[i]), kp_hi = std::max(kp_hi, run.steering_kp[i]);
    }
    md += format("- %s: kp %.3g to %.3g (mm/s)/mm over the run.\n", v.name.c_str(), kp_lo, kp_hi);
    s.curves.push_back(std::move(c));
  }
  s.summary_md = md;
  s.panels = {{"kp", "kp ((mm/s)/mm)"}, {"speed", "ground speed (mm/s)"}, {"e", "true lateral error (mm)"}};
  s.title = "Steering gain over a run with a speed step";
  s.x_label = "time since release (s)";
  return s;
}

StudyResult adaptive_steering_study(const StudyOptions& o) {
  const std::string paper = o.scenarios + "/paper-magnetic.json";
  const sim::Scenario base = sim::load_scenario_file(paper);
  const double cruise = base.spec.robot.firmware.balance.cruise_speed_mm_s;
  const double half_track = base.track.length_mm / 2;
  const auto& plant = base.spec.robot.plant;
  // The cases, none of them the tuning's: the second half of the paper track at 250 mm/s;
  // a robot with 40 % more body mass carried a third higher; the figure-eight's loops and
  // crossing; the junction route (forks, a merge, a spur) with its tags.
  const std::vector<Case> cases = {speed_step_case(paper, half_track),
                                   {"heavier robot",
                                    paper,
                                    {{"robot.plant.body_mass_kg", 1.4 * plant.body_mass_kg},
                                     {"robot.plant.com_height_m", 4.0 / 3.0 * plant.com_height_m}}},
                                   {"figure-eight", paper, {{"track", o.scenarios + "/tracks/figure-eight.json"}}},
                                   {"junction route", o.scenarios + "/junction-route.json", {}}};

  // The offline tuning: fixed kp and kd, on the paper run's training seeds (as the tune study).
  TuneSpec t = tune_spec_from(
      paper, {"robot.firmware.steering.kp_mm_s_per_mm=4:150", "robot.firmware.steering.kd_mm_s_per_mm_per_s=0:6"}, {});
  t.objective = Objective::iae;
  const int train = std::min(4, std::max(2, o.seeds / 6));
  for (int k = 1; k <= train; ++k) t.train_seeds.push_back(static_cast<uint64_t>(k));
  t.evaluations = 30;
  t.jobs = o.jobs;
  const TuneResult tuned = run_tune(t, [&](int k, double, double best) {
    if (o.log && k % 10 == 0) o.log(format("studies: adaptive: offline tuning, evaluation %d, best IAE %.3g", k, best));
  });
  const Fields tuned_gains = {{t.params[0].path, tuned.tuned[0]}, {t.params[1].path, tuned.tuned[1]}};
  Variant tuned_scheduled = speed_schedule(cruise);
  tuned_scheduled.name = "tuned, speed-scheduled";
  tuned_scheduled.color = 3;
  tuned_scheduled.fields.insert(tuned_scheduled.fields.end(), tuned_gains.begin(), tuned_gains.end());
  const std::vector<Variant> variants = {{"paper gains (fixed)", 0, {}},
                                         {"tuned offline (fixed)", 1, tuned_gains},
                                         speed_schedule(cruise),
                                         tuned_scheduled};

  std::vector<uint64_t> seeds;
  for (int k = 0; k < o.seeds; ++k) seeds.push_back(static_cast<uint64_t>(2001 + k));
  StudyResult s;
  s.folder = "adaptive";
  std::vector<std::vector<Outcome>> table(variants.size());
  for (std::size_t vi = 0; vi < variants.size(); ++vi) {
    StudyCurve curve{variants[vi].name, variants[vi].color, {}, {}};
    for (std::size_t ci = 0; ci < cases.size(); ++ci) {
      if (o.log) o.log(format("studies: adaptive: %s, %s", cases[ci].name.c_str(), variants[vi].name.c_str()));
      const Outcome r = run_case(cases[ci], variants[vi], seeds, o, o.out + format("/adaptive/runs-%zu-%zu", ci, vi));
      table[vi].push_back(r);
      curve.x.push_back(static_cast<double>(ci + 1));
      curve.series["completion"].push_back(r.completion);
      curve.series[metric_path(Metric::overall_rmse_mm)].push_back(r.rmse_mm);
    }
    s.curves.push_back(std::move(curve));
  }

  std::string md = "# Adaptive steering: the paper's gains, offline-tuned gains and speed-scheduled kp\n\n";
  md += format(
      "Tuned offline: kp %.3g, kd %.3g (from the paper's %g, %g), Nelder–Mead on IAE over %s of the "
      "paper run. The schedule: kp = kp_paper v / %g mm/s (the paper run's cruise speed), held within "
      "[%g, %g] of it, kd unchanged. Each case on %s (2001–%d); medians over completed runs.\n\n",
      tuned.tuned[0], tuned.tuned[1], tuned.start[0], tuned.start[1], counted(train, "training seed").c_str(), cruise,
      base.spec.robot.firmware.steering.speed_scale_min, base.spec.robot.firmware.steering.speed_scale_max,
      counted(o.seeds, "held-out seed").c_str(), 2000 + o.seeds);
  md += "| case | ";
  for (const Variant& v : variants) md += v.name + " RMSE (mm) | completion | ";
  md += "\n|---|";
  for (std::size_t k = 0; k < variants.size(); ++k) md += "---|---|";
  md += "\n";
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    md += format("| %zu. %s |", ci + 1, cases[ci].name.c_str());
    for (std::size_t vi = 0; vi < variants.size(); ++vi) {
      md += std::isfinite(table[vi][ci].rmse_mm) ? format(" %.2f |", table[vi][ci].rmse_mm) : std::string(" — |");
      md += format(" %.0f %% |", 100.0 * table[vi][ci].completion);
    }
    md += "\n";
  }
  md += "\n";
  // Where the schedule pays: against the same gains fixed (the paper's, the tuned ones), a
  // change of RMSE beyond 3 % either way; within that it makes no difference worth the name.
  const auto verdict = [](double fixed, double scheduled) {
    if (!std::isfinite(fixed) || !std::isfinite(scheduled)) return std::string("cannot be compared (runs lost)");
    const double change = 100.0 * (scheduled / fixed - 1.0);
    return format("%s (%+.1f %%)", change < -3.0 ? "pays" : change > 3.0 ? "costs" : "makes no difference", change);
  };
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    md += format("- %s: the schedule on the paper gains %s, on the tuned gains %s; tuning offline alone %+.1f %%.\n",
                 cases[ci].name.c_str(), verdict(table[0][ci].rmse_mm, table[2][ci].rmse_mm).c_str(),
                 verdict(table[1][ci].rmse_mm, table[3][ci].rmse_mm).c_str(),
                 100.0 * (table[1][ci].rmse_mm / table[0][ci].rmse_mm - 1.0));
  }
  md +=
      "\nThe schedule answers the measured speed only: at a constant cruise speed (cases 2–4) it leaves kp near its "
      "set value, so a heavier robot or another layout is not what it adapts to.\n";
  s.summary_md = md;
  s.panels = {{"completion", "completion"}, {metric_path(Metric::overall_rmse_mm), "RMSE, completed runs (mm)"}};
  s.title = "Adaptive steering on cases it was not tuned on: " + counted(o.seeds, "held-out seed") + " each";
  s.x_label = "case: 1 speed step, 2 heavier robot, 3 figure-eight, 4 junction route";
  return s;
}

}  // namespace magnav::experiments
