// What both executables do once their verbs are registered: parse, run the chosen verb's
// action, and turn every error into one line on stderr with exit code 2.
#pragma once

#include <CLI/CLI.hpp>

#include "apps/magnav/commands.hpp"

namespace magnav::cli {

// The program's CLI with its name, description and --version.
void init_app(CLI::App& app);
int run_app(CLI::App& app, const Action& action, int argc, char** argv);

}  // namespace magnav::cli
