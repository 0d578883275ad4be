// magnav track info TRACK.json: the laid-out geometry as JSON on stdout.
#include <cstdio>
#include <memory>
#include <string>

#include "apps/magnav/commands.hpp"
#include "core/track_json.hpp"

namespace magnav::cli {

void add_track_command(CLI::App& app, Action& action) {
  CLI::App* track = app.add_subcommand("track", "Inspect track files");
  track->require_subcommand(1);
  CLI::App* info = track->add_subcommand("info", "Print a track's length, pieces and regions as JSON");
  auto path = std::make_shared<std::string>();
  info->add_option("TRACK", *path, "track JSON file")->required();
  info->callback([&action, path] {
    action = [path] {
      Track t = load_track_file(*path);
      std::string text = track_info_json(t).dump(2);
      std::printf("%s\n", text.c_str());
      return 0;
    };
  });
}

}  // namespace magnav::cli
