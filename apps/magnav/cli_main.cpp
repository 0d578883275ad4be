#include "apps/magnav/cli_main.hpp"

#include <cstdio>
#include <exception>

#include "core/error.hpp"
#include "core/huge_pages.hpp"

namespace magnav::cli {

void init_app(CLI::App& app) {
  app.description("MagNav: simulate, analyse and render a self-balancing line-following robot");
  app.name("magnav");
  app.require_subcommand(1);
  app.set_version_flag("--version", "magnav 0.1.0");
}

int run_app(CLI::App& app, const Action& action, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "magnav: %s (see --help)\n", e.what());
    return 2;
  }
  // Sweeps, studies, tuning and the figures simulate run after run: what one run frees is
  // kept for the next rather than handed back and faulted in afresh (huge_pages.hpp).
  keep_freed_memory_for_reuse();
  try {
    return action ? action() : 2;
  } catch (const magnav::InputError& e) {
    std::fprintf(stderr, "magnav: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magnav: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace magnav::cli
