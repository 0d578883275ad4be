// magnav options: every declared option and field (analyze's, the segmenting rule's, a
// course's, a scenario's, the firmware's) with unit, range and default, as the Markdown of
// docs/options.md.
#include <cstdio>

#include "apps/magnav/commands.hpp"
#include "apps/magnav/options_page.hpp"

namespace magnav::cli {

void add_options_command(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand(
      "options", "Print every option and scenario field with its unit, range and default (docs/options.md)");
  c->callback([&action] {
    action = [] {
      std::fputs(options_page_markdown().c_str(), stdout);
      return 0;
    };
  });
}

}  // namespace magnav::cli
