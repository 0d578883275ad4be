// magnav: one program, one sub-command per job. Exit codes: 0 ok, 1 a check failed,
// 2 bad input or usage (one line on stderr naming the file, line and column or JSON path).
// This executable links no renderer; the verbs that draw run in magnav-render
// (render_forwarding.hpp).
#include <CLI/CLI.hpp>

#include "apps/magnav/cli_main.hpp"
#include "apps/magnav/commands.hpp"
#include "apps/magnav/render_forwarding.hpp"

int main(int argc, char** argv) {
  magnav::cli::set_memory_policy(argc, argv);
  if (magnav::cli::needs_renderer(argc, argv)) return magnav::cli::exec_renderer(argv);
  CLI::App app;
  magnav::cli::init_app(app);
  magnav::cli::Action action;
  magnav::cli::add_track_command(app, action);
  magnav::cli::add_log_command(app, action);
  magnav::cli::add_analyze_commands(app, action, nullptr);
  magnav::cli::add_report_command(app, action, nullptr);
  magnav::cli::add_simulate_command(app, action);
  magnav::cli::add_sweep_command(app, action);
  magnav::cli::add_tune_command(app, action);
  magnav::cli::add_options_command(app, action);
  magnav::cli::add_render_verb_listing(app);
  return magnav::cli::run_app(app, action, argc, argv);
}
