#include "experiments/tuning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json_path.hpp"
#include "core/option_names.hpp"
#include "core/stats.hpp"
#include "experiments/sweep.hpp"

namespace magnav::experiments {

namespace {

// What a run that does not complete scores: the error that counts as lost, held for the
// whole metric (for IAE, over the time a completed run takes). Worse than any completed run.
double penalty(Objective objective, const sim::Scenario& sc) {
  const double e = sc.spec.end.rule.lost_threshold_mm;
  if (objective != Objective::iae) return e;
  return e * sc.track.length_mm / sc.spec.robot.firmware.balance.cruise_speed_mm_s;
}

struct Scores {
  double objective = 0;  // mean per-run value, penalties included
  double completion = 0;
  double rmse_median = NAN;
  double pitch_std_median = NAN;
  bool any_metric = false;  // some completed run had the objective's metric
};

// The scenario with the parameters at x.
sim::ScenarioSpec at_point(const sim::ScenarioSpec& base, const std::vector<TuneParam>& params,
                           const std::vector<double>& x) {
  sim::ScenarioSpec sc = base;
  for (std::size_t i = 0; i < params.size(); ++i)
    sim::set_scenario_value(sc, params[i].path, x[i], {"tune", params[i].path});
  return sc;
}

Scores score_point(const sim::ScenarioSpec& base, const std::vector<TuneParam>& params, const std::vector<double>& x,
                   const std::vector<uint64_t>& seeds, Objective objective, int jobs) {
  const SweepSpec spec = make_sweep("tune", at_point(base, params, x), seeds, {}, "tune");
  const double worst = penalty(objective, spec.points.front());
  const SweepOutcome outcome = run_sweep(spec, expand_sweep(spec), jobs, nullptr);
  Scores out;
  std::vector<double> rmse, pitch;
  for (const std::optional<ScoredRun>& r : outcome.results) {
    const bool done = r->metrics.status == RunStatus::completed;
    const std::optional<double> v = metric_value(*r, objective_metric(objective));
    const bool has = done && v;
    out.any_metric = out.any_metric || has;
    out.objective += has ? std::min(*v, worst) : worst;
    out.completion += done;
    if (const auto m = metric_value(*r, Metric::overall_rmse_mm); done && m) rmse.push_back(*m);
    if (const auto m = metric_value(*r, Metric::pitch_std_deg); done && m) pitch.push_back(*m);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, outcome.results.size()));
  out.objective /= n;
  out.completion /= n;
  out.rmse_median = median_of(rmse);
  out.pitch_std_median = median_of(pitch);
  return out;
}

TuneCheck compare(const std::string& name, const sim::ScenarioSpec& base, const TuneSpec& s, const TuneResult& r,
                  const std::vector<uint64_t>& seeds) {
  const Scores a = score_point(base, s.params, r.start, seeds, s.objective, s.jobs);
  const Scores b = score_point(base, s.params, r.tuned, seeds, s.objective, s.jobs);
  return {name,         seeds.size(),  a.objective,   b.objective,        a.completion,
          b.completion, a.rmse_median, b.rmse_median, a.pitch_std_median, b.pitch_std_median};
}

// The value the run would use (the scenario's, or the default); NAN when it is not a number.
double effective_value(const sim::ScenarioSpec& sc, const std::string& path) {
  const std::optional<nlohmann::json> v = sim::scenario_value(sc, path);
  return v && v->is_number() ? v->get<double>() : NAN;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

Objective parse_objective(const std::string& name) {
  for (Objective o : {Objective::iae, Objective::rmse, Objective::curve_steady}) {
    if (name == objective_name(o)) return o;
  }
  throw InputError("`objective`: expected iae, rmse or curve_steady, got \"" + name + "\"");
}

const char* objective_name(Objective o) {
  switch (o) {
    case Objective::iae:
      return "iae";
    case Objective::rmse:
      return "rmse";
    case Objective::curve_steady:
      return "curve_steady";
  }
  return "iae";
}

Metric objective_metric(Objective o) {
  switch (o) {
    case Objective::iae:
      return Metric::overall_iae_mm_s;
    case Objective::rmse:
      return Metric::overall_rmse_mm;
    case Objective::curve_steady:
      return Metric::curve_steady_state_mm;
  }
  return Metric::overall_iae_mm_s;
}

TuneParam parse_tune_param(const std::string& text) {
  const auto eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
  const auto fail = [&](const std::string& why) { throw InputError("`param` " + text + ": " + why); };
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos) fail("expected PATH=LO:HI");
  TuneParam p;
  p.path = text.substr(0, eq);
  char* end = nullptr;
  const std::string lo = text.substr(eq + 1, colon - eq - 1), hi = text.substr(colon + 1);
  p.lo = std::strtod(lo.c_str(), &end);
  if (lo.empty() || *end) fail("LO is not a number");
  p.hi = std::strtod(hi.c_str(), &end);
  if (hi.empty() || *end) fail("HI is not a number");
  if (!std::isfinite(p.lo) || !std::isfinite(p.hi) || !(p.lo < p.hi)) fail("need finite LO < HI");
  return p;
}

TuneSpec tune_spec_from(const std::string& scenario, const std::vector<std::string>& params,
                        const std::vector<std::string>& sets) {
  TuneSpec s;
  s.scenario = sim::load_scenario_spec_file(scenario);
  for (const std::string& t : sets) sim::apply_scenario_assignment(s.scenario, t, "`set`");
  sim::compile_scenario(s.scenario);  // the fixed edits must hold together
  for (const std::string& text : params) {
    const TuneParam p = parse_tune_param(text);
    const std::optional<nlohmann::json> v = sim::scenario_value(s.scenario, p.path);
    if (v && !v->is_number()) throw InputError(scenario + ": " + p.path + ": not a number, cannot be tuned");
    sim::ScenarioSpec trial = s.scenario;  // the path must name a field the scenario accepts
    sim::set_scenario_value(trial, p.path, 0.5 * (p.lo + p.hi), {"`param` " + text, ""});
    sim::compile_scenario(trial);
    s.params.push_back(p);
  }
  return s;
}

TuneResult run_tune(const TuneSpec& s, const TuneProgress& progress) {
  if (s.params.empty()) throw InputError("tune: give at least one `param` PATH=LO:HI");
  TuneResult r;
  std::vector<double> lo, hi;
  for (const TuneParam& p : s.params) {
    const double x0 = effective_value(s.scenario, p.path);
    r.start.push_back(std::isfinite(x0) ? std::clamp(x0, p.lo, p.hi) : 0.5 * (p.lo + p.hi));
    lo.push_back(p.lo);
    hi.push_back(p.hi);
  }
  bool checked = false;
  NelderMeadOptions o;
  o.max_evaluations = s.evaluations;
  o.f_tolerance = 1e-4;
  o.initial_step = 0.2;
  double best = INFINITY;
  int k = 0;
  r.search = minimize_nelder_mead(
      [&](const std::vector<double>& x) {
        const Scores sc = score_point(s.scenario, s.params, x, s.train_seeds, s.objective, s.jobs);
        if (!checked && !sc.any_metric && sc.completion > 0) {
          throw InputError(s.scenario.source + ": the objective " + objective_name(s.objective) + " (" +
                           metric_path(objective_metric(s.objective)) + ") is not measured on this track");
        }
        checked = true;
        best = std::min(best, sc.objective);
        if (progress) progress(++k, sc.objective, best);
        return sc.objective;
      },
      r.start, lo, hi, o);
  r.tuned = r.search.x;
  r.checks.push_back(compare("training seeds", s.scenario, s, r, s.train_seeds));
  if (!s.held_out_seeds.empty()) {
    r.checks.push_back(compare("held-out seeds", s.scenario, s, r, s.held_out_seeds));
    if (!s.second_track.empty()) {
      sim::ScenarioSpec other = s.scenario;
      sim::set_scenario_value(other, "track", s.second_track, {"`second_track`", ""});
      sim::compile_scenario(other);  // the second track must take the scenario
      r.checks.push_back(compare("held-out seeds, " + std::filesystem::path(s.second_track).stem().string(), other, s,
                                 r, s.held_out_seeds));
    }
  }
  return r;
}

nlohmann::json tune_to_json(const TuneSpec& s, const TuneResult& r) {
  nlohmann::json j;
  j["scenario"] = s.scenario.source;
  j["objective"] = {{"name", objective_name(s.objective)}, {"metric", metric_path(objective_metric(s.objective))}};
  j["train_seeds"] = s.train_seeds;
  j["held_out_seeds"] = s.held_out_seeds;
  for (std::size_t i = 0; i < s.params.size(); ++i) {
    j["params"].push_back({{"path", s.params[i].path},
                           {"lo", s.params[i].lo},
                           {"hi", s.params[i].hi},
                           {"start", r.start[i]},
                           {"tuned", r.tuned[i]}});
  }
  j["search"] = {{"method", "nelder-mead (box-projected)"},
                 {"evaluations", r.search.evaluations},
                 {"stop_reason", r.search.stop_reason},
                 {"best_objective", r.search.f}};
  for (const NelderMeadEvaluation& e : r.search.history)
    j["history"].push_back({{"x", e.x}, {"objective", number_or_null(e.f)}});
  for (const TuneCheck& c : r.checks) {
    j["checks"].push_back({{"name", c.name},
                           {"runs", c.runs},
                           {"start",
                            {{"objective", c.objective_start},
                             {"completion", c.completion_start},
                             {"rmse_median_mm", number_or_null(c.rmse_start)},
                             {"pitch_std_median_deg", number_or_null(c.pitch_std_start)}}},
                           {"tuned",
                            {{"objective", c.objective_tuned},
                             {"completion", c.completion_tuned},
                             {"rmse_median_mm", number_or_null(c.rmse_tuned)},
                             {"pitch_std_median_deg", number_or_null(c.pitch_std_tuned)}}}});
  }
  return j;
}

std::string tune_summary_md(const TuneSpec& s, const TuneResult& r) {
  std::string md = format(
      "Objective: %s (`%s`, mean over seeds; a run that does not complete scores the lost "
      "error held throughout). Nelder–Mead, %d evaluations of %s, stopped by %s.\n\n",
      objective_name(s.objective), metric_path(objective_metric(s.objective)), r.search.evaluations,
      counted(static_cast<long long>(s.train_seeds.size()), "training seed").c_str(), r.search.stop_reason.c_str());
  md += "| parameter | range | start | tuned |\n|---|---|---|---|\n";
  for (std::size_t i = 0; i < s.params.size(); ++i) {
    md += format("| `%s` | %g … %g | %.3g | %.3g |\n", s.params[i].path.c_str(), s.params[i].lo, s.params[i].hi,
                 r.start[i], r.tuned[i]);
  }
  md +=
      "\n| runs | seeds | objective start | objective tuned | change | completion | median RMSE (mm) | median pitch "
      "std (deg) |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const TuneCheck& c : r.checks) {
    const auto two = [](double v) { return std::isfinite(v) ? format("%.2f", v) : std::string("—"); };
    md += format("| %s | %zu | %.3g | %.3g | %+.1f %% | %.0f %% → %.0f %% | ", c.name.c_str(), c.runs,
                 c.objective_start, c.objective_tuned, 100.0 * (c.objective_tuned / c.objective_start - 1.0),
                 100 * c.completion_start, 100 * c.completion_tuned) +
          two(c.rmse_start) + " → " + two(c.rmse_tuned) + " | " + two(c.pitch_std_start) + " → " +
          two(c.pitch_std_tuned) + " |\n";
  }
  if (!r.checks.empty() && r.checks.front().completion_start == 0 && r.checks.front().completion_tuned == 0) {
    md += spell_options(
        "\nNo training run completed, at the start or after tuning: every candidate scored the penalty, so "
        "the objective was flat and the search could not move. Tune where the runs can complete (e.g. `set` "
        "environment.light_zones_enabled=false for IR).\n",
        OptionSpelling::cli);  // the summary tells its reader the command line
  }
  return md;
}

nlohmann::json tuned_patch(const TuneSpec& s, const TuneResult& r) {
  nlohmann::json patch = nlohmann::json::object();
  for (std::size_t i = 0; i < s.params.size(); ++i) {
    const std::string& p = s.params[i].path;
    set_json_at(patch, p.rfind("robot.", 0) == 0 ? "overrides." + p.substr(6) : p, r.tuned[i]);
  }
  return patch;
}

namespace {

std::string second_track_file(const TuneJob& job) {
  if (job.second_track == "none") return "";
  if (job.second_track != "auto") return job.second_track;
  const auto beside = std::filesystem::path(job.scenario).parent_path() / "tracks" / "figure-eight.json";
  return std::filesystem::exists(beside) ? beside.lexically_normal().string() : "";
}

}  // namespace

TuneJobResult run_tune_job(const TuneJob& job, const std::function<void(const std::string&)>& log) {
  TuneSpec s = tune_spec_from(job.scenario, job.params, job.sets);
  s.objective = parse_objective(job.objective);
  for (int k = 0; k < job.seeds; ++k) s.train_seeds.push_back(static_cast<uint64_t>(job.seed + k));
  for (int k = 0; k < job.held_out; ++k) s.held_out_seeds.push_back(static_cast<uint64_t>(job.seed + job.seeds + k));
  s.second_track = second_track_file(job);
  s.evaluations = job.evaluations;
  s.jobs = job.jobs;
  log(format("tune: %s, objective %s, %s, up to %d evaluations",
             counted(static_cast<long long>(s.params.size()), "parameter").c_str(), objective_name(s.objective),
             counted(job.seeds, "training seed").c_str(), job.evaluations));
  const TuneResult r = run_tune(s, [&](int k, double f, double best) {
    log(format("tune: evaluation %d/%d: objective %.4g (best %.4g)", k, job.evaluations, f, best));
  });
  std::filesystem::create_directories(job.out);
  write_file_atomically(job.out + "/tune.json", tune_to_json(s, r).dump(2) + "\n");
  write_file_atomically(job.out + "/tuned-patch.json", tuned_patch(s, r).dump(2) + "\n");
  TuneJobResult out;
  out.summary_md = "# Tuned steering: " + job.scenario + "\n\n" + tune_summary_md(s, r);
  out.params = s.params.size();
  write_file_atomically(job.out + "/summary.md", out.summary_md);
  return out;
}

}  // namespace magnav::experiments
