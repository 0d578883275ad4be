// magnav simulate SCENARIO.json [--seed N] [--set PATH=VALUE ...] [--out DIR]: one run of the simulator, the
// firmware inside it, scored by the analysis library.
#include <cstdio>
#include <memory>

#include "apps/magnav/commands.hpp"
#include "experiments/simulate_job.hpp"

namespace magnav::cli {

void add_simulate_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<experiments::SimulateJob>();
  CLI::App* c = app.add_subcommand("simulate", "Run one scenario: telemetry.csv, metrics.json, trace.json");
  c->add_option("SCENARIO", a->scenario, "scenario JSON file")->required();
  c->add_option("--seed", a->seed, "override the scenario's seed");
  c->add_option(
      "--set", a->sets,
      "PATH=VALUE: set a scenario field before the run (repeat), e.g. robot.firmware.steering.kp_mm_s_per_mm=20");
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  c->add_flag("--record-hal", a->record_hal,
              "also write hal-stream.bin: the firmware's HAL reads and ticks, to replay on a target");
  c->callback([&action, a] {
    action = [a] {
      std::printf("%s\n", experiments::run_simulate_job(*a, log_to_stderr).c_str());
      return 0;
    };
  });
}

}  // namespace magnav::cli
