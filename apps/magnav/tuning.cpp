#include "apps/magnav/tuning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "apps/magnav/run_scoring.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "firmware/params_json.hpp"
#include "sim/scenario.hpp"
#include "sim/sweep.hpp"

namespace magnav::cli {

namespace {

// What a run that does not complete scores: the error that counts as lost, held for the
// whole metric (for IAE, over the time a completed run takes). Worse than any completed run.
double penalty(const std::string& objective, const sim::Scenario& sc) {
  const double e = sc.end.lost_threshold_mm;
  if (objective != "iae") return e;
  return e * sc.track.length_mm / sc.robot.firmware.balance.cruise_speed_mm_s;
}

struct Scores {
  std::vector<nlohmann::json> metrics;  // one per seed
  double objective = 0;                 // mean per-run value, penalties included
  double completion = 0;
  double rmse_median = NAN;
  double pitch_std_median = NAN;
  bool any_metric = false;  // some completed run had the objective's metric
};

Scores score_point(const nlohmann::json& doc, const std::string& source, const std::vector<TuneParam>& params,
                   const std::vector<double>& x, const std::vector<uint64_t>& seeds, const std::string& objective,
                   int jobs) {
  sim::SweepSpec spec;
  spec.name = "tune";
  spec.scenario_source = source;
  spec.scenario = doc;
  for (std::size_t i = 0; i < params.size(); ++i) sim::set_json_path(spec.scenario, params[i].path, x[i]);
  spec.seeds = seeds;
  const sim::Scenario sc = sim::scenario_from_resolved(spec.scenario, source);
  const double worst = penalty(objective, sc);
  const std::string metric = objective_metric(objective);
  const auto runs = sim::expand_sweep(spec);
  const auto outcome = sim::run_sweep(
      spec, runs, jobs, [](const sim::Scenario& s, const sim::RunResult& r) { return score_run(r, s, "(tune)").metrics; },
      nullptr);
  Scores out;
  out.metrics = outcome.results;
  std::vector<double> rmse, pitch;
  for (const nlohmann::json& m : out.metrics) {
    const bool done = m["status"] == "completed";
    const nlohmann::json* v = json_at(m, metric);
    const bool has = done && v && v->is_number();
    out.any_metric = out.any_metric || has;
    out.objective += has ? std::min(v->get<double>(), worst) : worst;
    out.completion += done;
    if (const nlohmann::json* r = json_at(m, "overall.rmse_mm"); done && r && r->is_number()) rmse.push_back(r->get<double>());
    if (const nlohmann::json* q = json_at(m, "pitch.std_deg"); done && q && q->is_number()) pitch.push_back(q->get<double>());
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, out.metrics.size()));
  out.objective /= n;
  out.completion /= n;
  out.rmse_median = median_of(rmse);
  out.pitch_std_median = median_of(pitch);
  return out;
}

TuneCheck compare(const std::string& name, const nlohmann::json& doc, const TuneSpec& s, const TuneResult& r,
                  const std::vector<uint64_t>& seeds) {
  const Scores a = score_point(doc, s.scenario_source, s.params, r.start, seeds, s.objective, s.jobs);
  const Scores b = score_point(doc, s.scenario_source, s.params, r.tuned, seeds, s.objective, s.jobs);
  return {name,          seeds.size(),  a.objective,         b.objective,        a.completion,
          b.completion,  a.rmse_median, b.rmse_median,       a.pitch_std_median, b.pitch_std_median};
}

// "PATH=VALUE": the value as JSON (numbers, true/false), else as a string ("error").
void apply_set(nlohmann::json& doc, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set " + text + ": expected PATH=VALUE");
  const std::string value = text.substr(eq + 1);
  nlohmann::json v = nlohmann::json::parse(value, nullptr, false);
  sim::set_json_path(doc, text.substr(0, eq), v.is_discarded() ? nlohmann::json(value) : v);
}

// The value the run would use: the scenario's, else for firmware fields the firmware's
// default as the parameter table reports it; NAN when neither is known.
double effective_value(const nlohmann::json& doc, const sim::Scenario& sc, const std::string& path) {
  if (const nlohmann::json* v = json_at(doc, path); v && v->is_number()) return v->get<double>();
  const std::string prefix = "robot.firmware.";
  if (path.rfind(prefix, 0) != 0) return NAN;
  const nlohmann::json all = fw::firmware_params_to_json(sc.robot.firmware);
  const auto it = all.find(path.substr(prefix.size()));
  return it != all.end() && (*it)["value"].is_number() ? (*it)["value"].get<double>() : NAN;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

std::string objective_metric(const std::string& objective) {
  if (objective == "iae") return "overall.iae_mm_s";
  if (objective == "rmse") return "overall.rmse_mm";
  if (objective == "curve_steady") return "by_kind.curve.steady_state_mm";
  throw InputError("--objective: expected iae, rmse or curve_steady, got \"" + objective + "\"");
}

TuneParam parse_tune_param(const std::string& text) {
  const auto eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
  const auto fail = [&](const std::string& why) { throw InputError("--param " + text + ": " + why); };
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
  s.scenario_source = scenario;
  s.scenario = sim::resolve_scenario_file(scenario);
  for (const std::string& t : sets) apply_set(s.scenario, t);
  sim::scenario_from_resolved(s.scenario, scenario);  // the fixed edits must load
  for (const std::string& text : params) {
    const TuneParam p = parse_tune_param(text);
    const nlohmann::json* v = json_at(s.scenario, p.path);
    if (v && !v->is_number()) throw InputError(scenario + ": " + p.path + ": not a number, cannot be tuned");
    nlohmann::json trial = s.scenario;  // the path must name a field the scenario accepts
    sim::set_json_path(trial, p.path, 0.5 * (p.lo + p.hi));
    sim::scenario_from_resolved(trial, scenario);
    s.params.push_back(p);
  }
  return s;
}

TuneResult run_tune(const TuneSpec& s, const TuneProgress& progress) {
  if (s.params.empty()) throw InputError("tune: give at least one --param PATH=LO:HI");
  objective_metric(s.objective);
  TuneResult r;
  std::vector<double> lo, hi;
  const sim::Scenario base = sim::scenario_from_resolved(s.scenario, s.scenario_source);
  for (const TuneParam& p : s.params) {
    const double x0 = effective_value(s.scenario, base, p.path);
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
        const Scores sc = score_point(s.scenario, s.scenario_source, s.params, x, s.train_seeds, s.objective, s.jobs);
        if (!checked && !sc.any_metric && sc.completion > 0) {
          throw InputError(s.scenario_source + ": the objective " + s.objective + " (" + objective_metric(s.objective) +
                           ") is not measured on this track");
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
      nlohmann::json other = s.scenario;
      other["track"] = s.second_track;
      r.checks.push_back(compare("held-out seeds, " + std::filesystem::path(s.second_track).stem().string(), other, s, r, s.held_out_seeds));
    }
  }
  return r;
}

nlohmann::json tune_to_json(const TuneSpec& s, const TuneResult& r) {
  nlohmann::json j;
  j["scenario"] = s.scenario_source;
  j["objective"] = {{"name", s.objective}, {"metric", objective_metric(s.objective)}};
  j["train_seeds"] = s.train_seeds;
  j["held_out_seeds"] = s.held_out_seeds;
  for (std::size_t i = 0; i < s.params.size(); ++i) {
    j["params"].push_back({{"path", s.params[i].path}, {"lo", s.params[i].lo}, {"hi", s.params[i].hi},
                           {"start", r.start[i]}, {"tuned", r.tuned[i]}});
  }
  j["search"] = {{"method", "nelder-mead (box-projected)"}, {"evaluations", r.search.evaluations},
                 {"stop_reason", r.search.stop_reason}, {"best_objective", r.search.f}};
  for (const NelderMeadEvaluation& e : r.search.history) j["history"].push_back({{"x", e.x}, {"objective", number_or_null(e.f)}});
  for (const TuneCheck& c : r.checks) {
    j["checks"].push_back({{"name", c.name}, {"runs", c.runs},
                           {"start", {{"objective", c.objective_start}, {"completion", c.completion_start}, {"rmse_median_mm", number_or_null(c.rmse_start)}, {"pitch_std_median_deg", number_or_null(c.pitch_std_start)}}},
                           {"tuned", {{"objective", c.objective_tuned}, {"completion", c.completion_tuned}, {"rmse_median_mm", number_or_null(c.rmse_tuned)}, {"pitch_std_median_deg", number_or_null(c.pitch_std_tuned)}}}});
  }
  return j;
}

std::string tune_summary_md(const TuneSpec& s, const TuneResult& r) {
  std::string md = format("Objective: %s (`%s`, mean over seeds; a run that does not complete scores the lost "
                          "error held throughout). Nelder–Mead, %d evaluations of %zu training seeds, stopped by %s.\n\n",
                          s.objective.c_str(), objective_metric(s.objective).c_str(), r.search.evaluations,
                          s.train_seeds.size(), r.search.stop_reason.c_str());
  md += "| parameter | range | start | tuned |\n|---|---|---|---|\n";
  for (std::size_t i = 0; i < s.params.size(); ++i) {
    md += format("| `%s` | %g … %g | %.3g | %.3g |\n", s.params[i].path.c_str(), s.params[i].lo, s.params[i].hi, r.start[i],
                 r.tuned[i]);
  }
  md += "\n| runs | seeds | objective start | objective tuned | change | completion | median RMSE (mm) | median pitch std (deg) |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const TuneCheck& c : r.checks) {
    const auto two = [](double v) { return std::isfinite(v) ? format("%.2f", v) : std::string("—"); };
    md += format("| %s | %zu | %.3g | %.3g | %+.1f %% | %.0f %% → %.0f %% | ", c.name.c_str(), c.runs, c.objective_start,
                 c.objective_tuned, 100.0 * (c.objective_tuned / c.objective_start - 1.0), 100 * c.completion_start,
                 100 * c.completion_tuned) +
          two(c.rmse_start) + " → " + two(c.rmse_tuned) + " | " + two(c.pitch_std_start) + " → " + two(c.pitch_std_tuned) +
          " |\n";
  }
  if (!r.checks.empty() && r.checks.front().completion_start == 0 && r.checks.front().completion_tuned == 0) {
    md += "\nNo training run completed, at the start or after tuning: every candidate scored the penalty, so the "
          "objective was flat and the search could not move. Tune where the runs can complete (e.g. --set "
          "environment.light_zones_enabled=false for IR).\n";
  }
  return md;
}

nlohmann::json tuned_patch(const TuneSpec& s, const TuneResult& r) {
  nlohmann::json patch = nlohmann::json::object();
  for (std::size_t i = 0; i < s.params.size(); ++i) {
    const std::string& p = s.params[i].path;
    sim::set_json_path(patch, p.rfind("robot.", 0) == 0 ? "overrides." + p.substr(6) : p, r.tuned[i]);
  }
  return patch;
}

}  // namespace magnav::cli
