#include "apps/magnav/cli_main.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

#include "core/error.hpp"
#include "core/memory_policy.hpp"
#include "core/option_names.hpp"

namespace magnav::cli {

void init_app(CLI::App& app) {
  app.description("MagNav: simulate, analyse and render a self-balancing line-following robot");
  app.name("magnav");
  app.require_subcommand(1);
  app.set_version_flag("--version", "magnav 0.1.0");
}

namespace {

// "magnav track: unknown command "nosuch" (info)" when the first word after the commands
// that match is no command of theirs; "" otherwise (CLI11 only says one is required).
std::string unknown_command(const CLI::App& app, int argc, char** argv) {
  const CLI::App* at = &app;
  std::string path = app.get_name();
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') break;
    const auto subs = at->get_subcommands([](const CLI::App*) { return true; });
    if (subs.empty()) break;
    const auto named = std::find_if(subs.begin(), subs.end(), [&](const CLI::App* s) { return s->check_name(word); });
    if (named != subs.end()) {
      at = *named, path += " " + word;
      continue;
    }
    if (at->get_require_subcommand_min() == 0) break;
    std::string names;
    for (const CLI::App* s : subs) names += (names.empty() ? "" : ", ") + s->get_name();
    return path + ": unknown command \"" + word + "\" (one of: " + names + ")";
  }
  return "";
}

}  // namespace

void set_memory_policy(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "analyze") {
    reuse_freed_memory_for_big_buffers();
  } else {
    keep_freed_memory_for_reuse();
  }
}

int run_app(CLI::App& app, const Action& action, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    if (const std::string unknown = unknown_command(app, argc, argv); !unknown.empty()) {
      std::fprintf(stderr, "%s\n", unknown.c_str());
      return 2;
    }
    std::fprintf(stderr, "magnav: %s (see --help)\n", e.what());
    return 2;
  }
  try {
    return action ? action() : 2;
  } catch (const magnav::InputError& e) {
    std::fprintf(stderr, "magnav: %s\n", spell_options(e.what(), OptionSpelling::cli).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magnav: error: %s\n", spell_options(e.what(), OptionSpelling::cli).c_str());
    return 2;
  }
}

}  // namespace magnav::cli
