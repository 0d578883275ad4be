// magnav studies: questions the paper leaves open (light, air gap, speed, scheduling,
// auto-tuned steering), each a sweep, a figure and a Markdown summary.
#include <cstdio>
#include <memory>

#include "apps/magnav/commands.hpp"
#include "apps/magnav/render_forwarding.hpp"
#include "paper/jobs.hpp"

namespace magnav::cli {

void add_studies_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<paper::StudiesJob>();
  CLI::App* c = app.add_subcommand("studies", render_verb_description("studies"));
  c->add_option("--scenarios", a->scenarios, "folder with paper-magnetic.json and paper-ir.json")
      ->capture_default_str();
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  c->add_option("--seeds", a->seeds, "seeds per point")->check(CLI::Range(1, 10000))->capture_default_str();
  c->add_option("--jobs,-j", a->jobs, "worker threads")->check(CLI::Range(1, 256))->capture_default_str();
  c->callback([&action, a] {
    action = [a] {
      for (const std::string& md : paper::run_studies_job(*a, log_to_stderr)) std::printf("%s\n", md.c_str());
      return 0;
    };
  });
}

}  // namespace magnav::cli
