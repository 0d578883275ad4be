// One of the paper's simulated runs with everything its figures draw: the scenario, the
// simulator's result, the aligned samples and the scores, analysed once.
#pragma once

#include "analysis/align.hpp"
#include "experiments/scoring.hpp"
#include "render/playback.hpp"
#include "render/scene.hpp"
#include "sim/run_result.hpp"
#include "sim/scenario.hpp"

namespace magnav::paper {

struct PaperRun {
  sim::Scenario scenario;
  sim::RunResult run;
  AlignedRun aligned;
  experiments::ScoredRun scored;
};

// The robot as the scenario builds it: wheels, track width, where the sensors lead.
render::RobotLook robot_look_of(const sim::Scenario& sc);

// A simulated run as the renderer replays it: the telemetry's poses (wheel angles at the
// stepper's microsteps per revolution), the leading sensor, the aligned arc length and
// the true error.
render::RunPlayback playback_of(const sim::Scenario& sc, const TelemetryTable& telemetry, const AlignedRun& aligned);

}  // namespace magnav::paper
