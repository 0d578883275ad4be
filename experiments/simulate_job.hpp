// `magnav simulate` as a library call: one run of a scenario file into a run folder.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace magnav::experiments {

struct SimulateJob {
  std::string scenario;
  std::optional<uint64_t> seed;  // overrides the scenario's
  // PATH=VALUE edits of the scenario's fields before the run (as sweep's grid and tune's
  // --set make them), recorded in metrics.json
  std::vector<std::string> sets;
  std::string out = "out/run";
  // Also write hal-stream.bin: every HAL read and task tick, for a replay on a target
  // (firmware/target/hal_stream.hpp, scripts/target-check.sh).
  bool record_hal = false;
};

// Writes telemetry.csv, metrics.json, trace.json; `log` hears the run's name and seed.
// Returns a one-line summary: status, end reason, duration, distance and RMSE.
std::string run_simulate_job(const SimulateJob& job, const std::function<void(const std::string&)>& log);

}  // namespace magnav::experiments
