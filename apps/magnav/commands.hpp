// Each sub-command registers its options on the CLI and, when chosen, sets the action
// that main() runs after parsing: one call into the library per verb. Actions return the
// process exit code.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace magnav::cli {

using Action = std::function<int()>;

// Progress and notes go to stderr, one line each; results to stdout.
inline void log_to_stderr(const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); }

void add_track_command(CLI::App& app, Action& action);
void add_analyze_commands(CLI::App& app, Action& action);
void add_simulate_command(CLI::App& app, Action& action);
void add_sweep_command(CLI::App& app, Action& action);
void add_figures_commands(CLI::App& app, Action& action);
void add_studies_command(CLI::App& app, Action& action);
void add_validate_command(CLI::App& app, Action& action);
void add_tune_command(CLI::App& app, Action& action);

}  // namespace magnav::cli
