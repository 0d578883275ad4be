// magnav: one program, one sub-command per job. Exit codes: 0 ok, 1 a check failed,
// 2 bad input or usage (one line on stderr naming the file, line and column or JSON path).
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "apps/magnav/commands.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"MagNav: simulate, analyse and render a self-balancing line-following robot", "magnav"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "magnav 0.1.0");

  magnav::cli::Action action;
  magnav::cli::add_track_command(app, action);
  magnav::cli::add_analyze_commands(app, action);
  magnav::cli::add_simulate_command(app, action);
  magnav::cli::add_sweep_command(app, action);
  magnav::cli::add_figures_commands(app, action);
  magnav::cli::add_studies_command(app, action);
  magnav::cli::add_tune_command(app, action);
  magnav::cli::add_validate_command(app, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "magnav: %s (see --help)\n", e.what());
    return 2;
  }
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
