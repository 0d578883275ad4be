// magnav validate: the paper's Table I as a prediction with uncertainty (see
// experiments/validation.hpp): every cell's role, channel, 90 % band and the paper's value.
#include <cstdio>
#include <memory>

#include "apps/magnav/commands.hpp"
#include "apps/magnav/render_forwarding.hpp"
#include "paper/jobs.hpp"

namespace magnav::cli {

void add_validate_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<paper::ValidateJob>();
  CLI::App* c = app.add_subcommand("validate", render_verb_description("validate"));
  c->add_option("--spec", a->spec, "validation file: cells, roles, priors, calibrated knobs")->capture_default_str();
  c->add_option("--scenarios", a->scenarios, "folder with paper-magnetic.json and paper-ir.json")
      ->capture_default_str();
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  c->add_option("--samples", a->samples, "parameter sets (Latin hypercube), one seed each; 0: the spec's (1000)")
      ->check(CLI::Range(0, 1000000));
  c->add_option("--trajectories", a->trajectories, "Morris trajectories for the sensitivity; 0: the spec's")
      ->check(CLI::Range(0, 10000));
  c->add_option("--jobs,-j", a->jobs, "worker threads")->check(CLI::Range(1, 256))->capture_default_str();
  c->callback([&action, a] {
    action = [a] {
      std::printf("%s", paper::run_validate_job(*a, log_to_stderr).c_str());
      return 0;
    };
  });
}

}  // namespace magnav::cli
