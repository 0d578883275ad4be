// Monte Carlo sweeps: seeds x a grid of scenario fields (dotted paths, e.g.
// "environment.light_zone_lux" or "robot.firmware.steering.kp_mm_s_per_mm"), run on a
// thread pool and scored by score_run. The scenario is read once; each grid point is the
// scenario with its values set through the scenario's field table, built and checked
// before any run starts. Run i is the same run whatever the job count or shard, so results
// are reproducible and shards from a batch scheduler can be merged.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/scoring.hpp"
#include "sim/scenario.hpp"

namespace magnav::experiments {

struct GridAxis {
  std::string path;
  std::vector<nlohmann::json> values;
};

struct SweepSpec {
  std::string name;
  std::string source;          // the sweep file ("" when built in code)
  sim::ScenarioSpec scenario;  // the base scenario, read once
  std::vector<uint64_t> seeds;
  std::vector<GridAxis> grid;
  std::vector<std::string> columns;   // metrics.json paths written per run
  std::vector<sim::Scenario> points;  // the scenario at each grid point, last axis fastest
};

struct SweepRun {
  std::size_t index = 0;
  uint64_t seed = 0;
  std::size_t point = 0;
  std::vector<nlohmann::json> grid_values;  // one per axis
};

// The columns a sweep file without "columns" gets.
const std::vector<std::string>& default_sweep_columns();

// Validates the file, the scenario and every grid value and point.
SweepSpec load_sweep_file(const std::string& path);
// A sweep built in code (studies, tuning); grid errors name `source`.
SweepSpec make_sweep(std::string name, sim::ScenarioSpec scenario, std::vector<uint64_t> seeds,
                     std::vector<GridAxis> grid, const std::string& source);
std::vector<SweepRun> expand_sweep(const SweepSpec& spec);
// The scenario of one run: its grid point with the run's seed.
sim::Scenario sweep_scenario(const SweepSpec& spec, const SweepRun& run);

// What a sweep computes (scenario, grid, seeds, columns), so that cached runs of another
// sweep are never reused.
std::string sweep_fingerprint(const SweepSpec& spec);

using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

struct SweepControl {
  std::string cache_dir;                    // "" : no resume cache (run_cache.hpp)
  const std::atomic<bool>* stop = nullptr;  // set (a signal handler): stop handing out runs
  // Each run also scored along the regions each of these rules lays out (the validation's
  // landmark windows); with no cache only: a run read back has no telemetry to score again.
  std::vector<RegionRule> also_scored_with;
};

struct SweepOutcome {
  std::vector<std::optional<ScoredRun>> results;     // empty for runs not done (stopped)
  std::vector<std::vector<RunMetrics>> also_scored;  // [run][rule]: SweepControl::also_scored_with
  std::size_t resumed = 0;                           // read back from the cache
  bool complete = true;
};

// Runs `runs` on `jobs` threads; result k is runs[k] scored. Deterministic.
SweepOutcome run_sweep(const SweepSpec& spec, const std::vector<SweepRun>& runs, int jobs, const ProgressFn& progress,
                       const SweepControl& control = {});

}  // namespace magnav::experiments
