// magnav tune SCENARIO --param PATH=LO:HI ... --objective iae|rmse|curve_steady:
// Nelder–Mead over scenario fields (the steering gains), scored on training seeds, then
// checked against the start on held-out seeds and a second track. Writes tune.json,
// summary.md and tuned-patch.json (mergeable into a scenario file).
#include <cstdio>
#include <memory>

#include "apps/magnav/commands.hpp"
#include "experiments/tuning.hpp"

namespace magnav::cli {

void add_tune_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<experiments::TuneJob>();
  CLI::App* c =
      app.add_subcommand("tune", "Auto-tune scenario fields (steering gains) by Nelder-Mead on several seeds");
  c->add_option("SCENARIO", a->scenario, "scenario JSON file")->required();
  c->add_option("--param", a->params, "PATH=LO:HI, a field of the scenario to tune (repeat)")->required();
  c->add_option("--set", a->sets,
                "PATH=VALUE, a fixed edit before tuning (repeat), e.g. robot.firmware.steering.schedule=error");
  c->add_option("--objective", a->objective, "iae, rmse or curve_steady")->capture_default_str();
  c->add_option("--seeds", a->seeds, "training seeds per candidate")->check(CLI::Range(1, 1000))->capture_default_str();
  c->add_option("--seed", a->seed, "first training seed; held-out seeds follow the training ones")
      ->check(CLI::Range(0, 1 << 30))
      ->capture_default_str();
  c->add_option("--held-out", a->held_out, "held-out seeds for the check (0: none)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  c->add_option("--evaluations", a->evaluations, "budget of candidate evaluations")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  c->add_option("--second-track", a->second_track,
                "track file for the held-out check; auto: tracks/figure-eight.json beside the scenario; none")
      ->capture_default_str();
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  c->add_option("--jobs,-j", a->jobs, "worker threads")->check(CLI::Range(1, 256))->capture_default_str();
  c->callback([&action, a] {
    action = [a] {
      std::printf("%s", experiments::run_tune_job(*a, log_to_stderr).summary_md.c_str());
      return 0;
    };
  });
}

}  // namespace magnav::cli
