// A simulated run scored by the analysis library: the one way every command scores a run
// (simulate, sweeps, tuning, studies, the paper's figures), with the analysis options
// the scenario implies (its end rule), so that no two commands can score it differently.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/align.hpp"
#include "analysis/analyze.hpp"
#include "analysis/metrics.hpp"
#include "analysis/metrics_json.hpp"
#include "analysis/report.hpp"
#include "core/region_rule.hpp"
#include "sim/run_result.hpp"
#include "sim/scenario.hpp"

namespace magnav::experiments {

// The simulator's side of a run, as metrics.json's "simulation" section holds it.
struct SimulationSummary {
  // The scenario file; in a run folder's metrics.json relative to the folder (core/paths.hpp).
  std::string scenario;
  std::vector<std::string> sets;  // the edits made to it before the run, "PATH=VALUE" each
  uint64_t seed = 0;
  sim::EndReason end_reason = sim::EndReason::time_limit;
  double duration_s = 0.0;
  int64_t full_steps_lost[2] = {0, 0};
  bool hall_calibrated = false;
  double max_balance_period_jitter_us = 0.0;
};

struct ScoredRun {
  RunMetrics metrics;
  RunInputs inputs;  // the scenario's name, the telemetry's file (or "(in memory)"), the track file
  SimulationSummary simulation;
};

// The analysis as a scenario asks for it: its end rule, the defaults otherwise.
AnalysisOptions analysis_options_for(const sim::Scenario& sc);

// A run too short to analyse (it fell at once, or never armed) still gets metrics: the
// simulator's verdict over an empty run, every window null. With `aligned`, the aligned
// samples are returned too (figures draw them).
// `telemetry` names where the telemetry is kept ("(in memory)" for sweeps).
ScoredRun score_run(const sim::RunResult& run, const sim::Scenario& sc, const std::string& telemetry = "(in memory)",
                    AlignedRun* aligned = nullptr);

// The scenario a run folder's metrics.json names, as it ran: its file (relative to the
// folder), the edits recorded, the seed. Throws InputError naming the folder's metrics.json
// when the file is not where it says.
sim::Scenario scenario_of_run(const SimulationSummary& s, const std::string& run_dir);

// The run scored along the regions another rule lays out on its track (the same telemetry):
// a convention reported beside the declared one, or a window long enough for its event.
ScoredRun score_run_with_rule(const sim::RunResult& run, const sim::Scenario& sc, const RegionRule& rule);
// The same metrics from the run's alignment, which no region changes (score_run's `aligned`):
// only the metrics are worked out again.
RunMetrics metrics_along_rule(const AlignedRun& aligned, const sim::RunResult& run, const sim::Scenario& sc,
                              const RegionRule& rule);

// metrics.json: the analysis's metrics plus the "simulation" section.
nlohmann::json scored_run_to_json(const ScoredRun& r);
// The inverse over what metrics.json holds (a sweep's resume cache). Throws InputError.
ScoredRun scored_run_from_json(const nlohmann::json& j, const std::string& source);

// A run folder: telemetry.csv, metrics.json and trace.json, each written atomically.
// Returns the run scored with its telemetry file named. `sets`: the PATH=VALUE edits the
// scenario file was run with, recorded so that the folder's scenario can be rebuilt.
ScoredRun write_run_folder(const std::string& dir, const sim::RunResult& run, const sim::Scenario& sc,
                           AlignedRun* aligned = nullptr, const std::vector<std::string>& sets = {});

// Figures studies and tuning read off a scored run, each with its metrics.json path.
enum class Metric {
  overall_rmse_mm,
  overall_iae_mm_s,
  turn90_max_abs_mm,
  curve_steady_state_mm,
  pitch_std_deg,
  balance_jitter_us
};
const char* metric_path(Metric m);
std::optional<double> metric_value(const ScoredRun& r, Metric m);

}  // namespace magnav::experiments
