// trace.json: the task timeline of a run (for the paper's Fig. 8) and its jitter.
#pragma once

#include <nlohmann/json.hpp>

#include "sim/simulator.hpp"

namespace magnav::sim {

nlohmann::json trace_to_json(const RunResult& run, const ScenarioSpec& scenario);

}  // namespace magnav::sim
