// What both executables do once their verbs are registered: parse, run the chosen verb's
// action, and turn every error into one line on stderr with exit code 2.
#pragma once

#include <CLI/CLI.hpp>

#include "apps/magnav/commands.hpp"

namespace magnav::cli {

// The program's CLI with its name, description and --version.
void init_app(CLI::App& app);
// The process's memory policy, by its verb, set once in main: what one run frees is kept
// for the next (sweeps, studies, tuning and the figures simulate run after run), and for
// analyze one heap for all threads, so that a big buffer one frees is the next one's.
void set_memory_policy(int argc, char** argv);

int run_app(CLI::App& app, const Action& action, int argc, char** argv);

}  // namespace magnav::cli
