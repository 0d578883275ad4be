// magnav log info LOG: what a log file holds, as JSON on stdout.
#include <cstdio>
#include <memory>
#include <string>

#include "apps/magnav/commands.hpp"
#include "core/log_read.hpp"

namespace magnav::cli {

void add_log_command(CLI::App& app, Action& action) {
  CLI::App* log = app.add_subcommand("log", "Inspect log files");
  log->require_subcommand(1);
  CLI::App* info = log->add_subcommand(
      "info", "Print a log's format, rows, time span and columns (and which of them analyze reads) as JSON");
  auto path = std::make_shared<std::string>();
  auto topic = std::make_shared<std::string>();
  info->add_option("LOG", *path, "a telemetry CSV (any dialect), a TUM trajectory, an MCAP bag or a rosbag2 folder")
      ->required();
  info->add_option("--topic", *topic, "a bag's pose topic to read (default: the one that carries a pose)");
  info->callback([&action, path, topic] {
    action = [path, topic] {
      const std::string text = log_info_json(*path, *topic).dump(2);
      std::printf("%s\n", text.c_str());
      return 0;
    };
  });
}

}  // namespace magnav::cli
