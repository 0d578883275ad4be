// Each sub-command registers its options on the CLI and, when chosen, sets the action
// that main() runs after parsing. Actions return the process exit code.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace magnav::cli {

using Action = std::function<int()>;

void add_track_command(CLI::App& app, Action& action);
void add_analyze_commands(CLI::App& app, Action& action);
void add_simulate_command(CLI::App& app, Action& action);
void add_sweep_command(CLI::App& app, Action& action);
void add_figures_commands(CLI::App& app, Action& action);
void add_studies_command(CLI::App& app, Action& action);
void add_tune_command(CLI::App& app, Action& action);

}  // namespace magnav::cli
