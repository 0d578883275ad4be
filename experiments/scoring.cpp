#include "experiments/scoring.hpp"

#include <filesystem>

#include "analysis/metric_registry.hpp"
#include "analysis/route_taken.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_fields.hpp"
#include "core/paths.hpp"
#include "core/telemetry.hpp"
#include "sim/trace_json.hpp"

namespace magnav::experiments {

AnalysisOptions analysis_options_for(const sim::Scenario& sc) {
  AnalysisOptions opt;
  opt.metrics.end = sc.spec.end.rule;
  return opt;
}

ScoredRun score_run(const sim::RunResult& run, const sim::Scenario& sc, const std::string& telemetry,
                    AlignedRun* aligned) {
  ScoredRun out;
  out.inputs = {sc.spec.name, telemetry, sc.spec.track_source};
  const AnalysisOptions opt = analysis_options_for(sc);
  try {
    AnalysedRun a = analyze_run(AnalysisInput::of_table(run.telemetry, sc.spec.name), sc.track, opt);
    out.metrics = std::move(a.metrics);
    if (aligned) *aligned = std::move(a.aligned);
  } catch (const InputError&) {
    // Too little to align: report the simulator's verdict over an empty run.
    AlignedRun empty;
    empty.channel = Channel::truth;
    out.metrics = compute_run_metrics(empty, sc.track, opt.metrics);
    out.metrics.status = run.end_reason == sim::EndReason::fell ? RunStatus::fell : RunStatus::track_lost;
    std::string why = sim::end_reason_name(run.end_reason);
    if (!run.end_detail.empty()) why += ": " + run.end_detail;
    out.metrics.status_reason =
        "the run ended after " + std::to_string(run.telemetry.rows()) + " samples (" + why + ")";
    if (aligned) *aligned = AlignedRun{};
  }
  // On a track with junctions: the route planned and the branches driven (a wrong turn
  // shows here as well as in the error along the planned route).
  if (!sc.layout.branches.empty())
    out.metrics.route = RunMetrics::Route{sc.spec.route, branches_driven(TelemetryView::of(run.telemetry), sc.layout)};
  SimulationSummary& s = out.simulation;
  s.scenario = sc.spec.source;
  s.seed = sc.spec.seed;
  s.end_reason = run.end_reason;
  s.duration_s = run.duration_s;
  s.full_steps_lost[0] = run.full_steps_lost[0];
  s.full_steps_lost[1] = run.full_steps_lost[1];
  s.hall_calibrated = run.hall_calibrated;
  s.max_balance_period_jitter_us = run.max_balance_period_jitter_us;
  return out;
}

nlohmann::json scored_run_to_json(const ScoredRun& r) {
  nlohmann::json j = metrics_to_json(r.metrics, r.inputs);
  const SimulationSummary& s = r.simulation;
  j["simulation"] = {{"scenario", s.scenario},
                     {"seed", s.seed},
                     {"end_reason", sim::end_reason_name(s.end_reason)},
                     {"duration_s", s.duration_s},
                     {"full_steps_lost", {s.full_steps_lost[0], s.full_steps_lost[1]}},
                     {"hall_calibrated", s.hall_calibrated},
                     {"max_balance_period_jitter_us", s.max_balance_period_jitter_us}};
  if (!s.sets.empty()) j["simulation"]["set"] = s.sets;
  return j;
}

ScoredRun scored_run_from_json(const nlohmann::json& j, const std::string& source) {
  ScoredRun r;
  r.metrics = metrics_from_json(j, source, &r.inputs);
  const JsonFields f(source);
  const nlohmann::json& s = f.at(j, "simulation", "");
  if (!s.is_object()) f.fail("/simulation", "expected an object");
  const std::string at = "/simulation";
  r.simulation.scenario = f.text(s, "scenario", at);
  if (s.contains("set")) {
    const nlohmann::json& sets = s["set"];
    if (!sets.is_array()) f.fail(at + "/set", "expected a list of PATH=VALUE edits");
    for (std::size_t i = 0; i < sets.size(); ++i) {
      if (!sets[i].is_string()) f.fail(at + "/set/" + std::to_string(i), "expected a PATH=VALUE edit");
      r.simulation.sets.push_back(sets[i].get<std::string>());
    }
  }
  r.simulation.seed = f.unsigned64(s, "seed", at);
  const std::string reason = f.text(s, "end_reason", at);
  const auto parsed = sim::end_reason_from_name(reason);
  if (!parsed) f.fail(at + "/end_reason", "unknown end reason \"" + reason + "\"");
  r.simulation.end_reason = *parsed;
  r.simulation.duration_s = f.number(s, "duration_s", at);
  const nlohmann::json& lost = f.at(s, "full_steps_lost", at);
  if (!lost.is_array() || lost.size() != 2) f.fail(at + "/full_steps_lost", "expected two counts, left and right");
  r.simulation.full_steps_lost[0] = f.integer64(lost[0], at + "/full_steps_lost/0");
  r.simulation.full_steps_lost[1] = f.integer64(lost[1], at + "/full_steps_lost/1");
  r.simulation.hall_calibrated = f.boolean(s, "hall_calibrated", at);
  r.simulation.max_balance_period_jitter_us = f.number(s, "max_balance_period_jitter_us", at);
  return r;
}

ScoredRun write_run_folder(const std::string& dir, const sim::RunResult& run, const sim::Scenario& sc,
                           AlignedRun* aligned, const std::vector<std::string>& sets) {
  // The folder names its files relative to itself, as its scenario (a report finds them
  // from any working folder).
  ScoredRun scored = score_run(run, sc, "telemetry.csv", aligned);
  scored.inputs.track = path_from_folder(dir, sc.spec.track_source);
  scored.simulation.scenario = path_from_folder(dir, sc.spec.source);
  scored.simulation.sets = sets;
  write_telemetry_csv(dir + "/telemetry.csv", run.telemetry);
  write_file_atomically(dir + "/metrics.json", scored_run_to_json(scored).dump(2) + "\n");
  write_file_atomically(dir + "/trace.json", sim::trace_to_json(run, sc.spec).dump(1) + "\n");
  return scored;
}

ScoredRun score_run_with_rule(const sim::RunResult& run, const sim::Scenario& sc, const RegionRule& rule) {
  sim::Scenario alt = sc;
  alt.track.regions = regions_by_rule(alt.track, rule);
  return score_run(run, alt);
}

RunMetrics metrics_along_rule(const AlignedRun& aligned, const sim::RunResult& run, const sim::Scenario& sc,
                              const RegionRule& rule) {
  if (aligned.t_s.empty()) return score_run_with_rule(run, sc, rule).metrics;  // too little to align: its own verdict
  Track along = sc.track;
  along.regions = regions_by_rule(along, rule);
  RunMetrics m = compute_run_metrics(aligned, along, analysis_options_for(sc).metrics);
  if (!sc.layout.branches.empty())
    m.route = RunMetrics::Route{sc.spec.route, branches_driven(TelemetryView::of(run.telemetry), sc.layout)};
  return m;
}

sim::Scenario scenario_of_run(const SimulationSummary& s, const std::string& run_dir) {
  const std::string file = path_in_folder(run_dir, s.scenario);
  if (!std::filesystem::is_regular_file(file)) {
    throw InputError(run_dir + "/metrics.json: /simulation/scenario: " + s.scenario + " (from the run folder: " + file +
                     "): no such file; the run's scenario has moved since it was simulated: simulate it again");
  }
  sim::ScenarioSpec spec = sim::load_scenario_spec_file(file);
  for (const std::string& e : s.sets)
    sim::apply_scenario_assignment(spec, e, run_dir + "/metrics.json: /simulation/set:");
  spec.seed = s.seed;
  return sim::compile_scenario(spec);
}

const char* metric_path(Metric m) {
  switch (m) {
    case Metric::overall_rmse_mm:
      return "overall.rmse_mm";
    case Metric::overall_iae_mm_s:
      return "overall.iae_mm_s";
    case Metric::turn90_max_abs_mm:
      return "by_kind.turn90.max_abs_mm";
    case Metric::curve_steady_state_mm:
      return "by_kind.curve.steady_state_mm";
    case Metric::pitch_std_deg:
      return "pitch.std_deg";
    case Metric::balance_jitter_us:
      return "simulation.max_balance_period_jitter_us";
  }
  return "";
}

// The run's figures through the registry (analysis/metric_registry.hpp); the simulation's
// own, which a log has not, from the scored run.
std::optional<double> metric_value(const ScoredRun& r, Metric m) {
  if (m == Metric::balance_jitter_us) return r.simulation.max_balance_period_jitter_us;
  return find_metric(metric_path(m))->read(r.metrics);
}

}  // namespace magnav::experiments
