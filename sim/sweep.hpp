// Monte Carlo sweeps: seeds x a grid of scenario fields (dotted paths into the resolved
// scenario, e.g. "environment.light_zone_lux" or "robot.firmware.steering.kp_mm_s_per_mm"),
// run on a thread pool. Run i is the same run whatever the job count or shard, so results
// are reproducible and shards can be merged by a batch scheduler.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace magnav::sim {

struct GridAxis {
  std::string path;
  std::vector<nlohmann::json> values;
};

struct SweepSpec {
  std::string name;
  std::string source;
  nlohmann::json scenario;  // resolved
  std::string scenario_source;
  std::vector<uint64_t> seeds;
  std::vector<GridAxis> grid;
  std::vector<std::string> columns;  // metric paths written per run
};

struct SweepRun {
  std::size_t index = 0;
  uint64_t seed = 0;
  std::vector<nlohmann::json> grid_values;  // one per axis
};

// Validates the file, the scenario and every grid value (each combination is loaded once).
SweepSpec load_sweep_file(const std::string& path);
std::vector<SweepRun> expand_sweep(const SweepSpec& spec);
// The scenario of one run.
Scenario sweep_scenario(const SweepSpec& spec, const SweepRun& run);
// Sets a dotted path in a JSON document, creating objects on the way.
void set_json_path(nlohmann::json& doc, const std::string& dotted, const nlohmann::json& value);

using ScoreFn = std::function<nlohmann::json(const Scenario&, const RunResult&)>;
using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

// Runs `runs` on `jobs` threads; result i is score(run i). Deterministic.
std::vector<nlohmann::json> run_sweep(const SweepSpec& spec, const std::vector<SweepRun>& runs, int jobs,
                                      const ScoreFn& score, const ProgressFn& progress);

}  // namespace magnav::sim
