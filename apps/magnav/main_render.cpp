// magnav-render: every verb of magnav, the ones that draw included (figures, video,
// studies, validate, analyze --figures). magnav execs it for those; it runs the others too.
#include <CLI/CLI.hpp>

#include "apps/magnav/cli_main.hpp"
#include "apps/magnav/commands.hpp"
#include "views/jobs.hpp"

int main(int argc, char** argv) {
  magnav::cli::set_memory_policy(argc, argv);
  CLI::App app;
  magnav::cli::init_app(app);
  magnav::cli::Action action;
  magnav::cli::add_track_command(app, action);
  magnav::cli::add_log_command(app, action);
  magnav::cli::add_analyze_commands(app, action, &magnav::views::run_analyze_with_figures);
  magnav::cli::add_report_command(app, action, &magnav::views::draw_report_figures);
  magnav::cli::add_simulate_command(app, action);
  magnav::cli::add_sweep_command(app, action);
  magnav::cli::add_tune_command(app, action);
  magnav::cli::add_options_command(app, action);
  magnav::cli::add_figures_commands(app, action);
  magnav::cli::add_studies_command(app, action);
  magnav::cli::add_validate_command(app, action);
  return magnav::cli::run_app(app, action, argc, argv);
}
