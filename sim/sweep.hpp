// Monte Carlo sweeps: seeds x a grid of scenario fields (dotted paths into the resolved
// scenario, e.g. "environment.light_zone_lux" or "robot.firmware.steering.kp_mm_s_per_mm"),
// run on a thread pool. Run i is the same run whatever the job count or shard, so results
// are reproducible and shards can be merged by a batch scheduler.
#pragma once

#include <atomic>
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

struct SweepControl {
  // Each finished run is also written to cache_dir/run-<index>.json (atomically) and, on
  // a later call, read back instead of being run again: a killed sweep resumes.
  std::string cache_dir;
  // Set (e.g. by a SIGTERM handler) to stop handing out runs; runs in flight finish.
  const std::atomic<bool>* stop = nullptr;
};

struct SweepOutcome {
  std::vector<nlohmann::json> results;  // null for runs not done (stopped)
  std::size_t resumed = 0;              // read back from the cache
  bool complete = true;
};

// Runs `runs` on `jobs` threads; result i is score(run i). Deterministic.
SweepOutcome run_sweep(const SweepSpec& spec, const std::vector<SweepRun>& runs, int jobs, const ScoreFn& score,
                       const ProgressFn& progress, const SweepControl& control = {});

// A fingerprint of what a sweep computes (scenario, grid, seeds, columns), so that cached
// runs of a different sweep are never reused.
std::string sweep_fingerprint(const SweepSpec& spec);

}  // namespace magnav::sim
