// A simulated run scored by the analysis library, shared by simulate, sweep and figures.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/metrics.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace magnav::cli {

struct ScoredRun {
  RunMetrics run_metrics;
  nlohmann::json metrics;  // metrics.json, with a "simulation" section added
};

// A run too short to analyse (it fell at once, or never armed) still gets a metrics
// object: status from the simulator, every window null.
ScoredRun score_run(const sim::RunResult& run, const sim::Scenario& sc, const std::string& telemetry_name);

// The median (upper median for an even count), NAN for none.
double median_of(std::vector<double> v);

// The value at a dotted path ("overall.rmse_mm"), or nullptr.
const nlohmann::json* json_at(const nlohmann::json& j, const std::string& dotted);

// A run folder: telemetry.csv, then metrics.json and trace.json (each file atomic).
// Returns the scored run.
ScoredRun write_run_folder(const std::string& dir, const sim::RunResult& run, const sim::Scenario& sc);

}  // namespace magnav::cli
