// magnav track info TRACK.json: the laid-out geometry as JSON on stdout.
#include <cstdio>
#include <memory>
#include <string>

#include "apps/magnav/commands.hpp"
#include "apps/magnav/field_options.hpp"
#include "core/track_file.hpp"
#include "core/track_json.hpp"

namespace magnav::cli {

void add_track_command(CLI::App& app, Action& action) {
  CLI::App* track = app.add_subcommand("track", "Inspect track files");
  track->require_subcommand(1);
  CLI::App* info = track->add_subcommand(
      "info", "Print a track's length, pieces and regions (or the segments found from its curvature) as JSON");
  auto path = std::make_shared<std::string>();
  auto rule = std::make_shared<SegmentRule>();
  auto course = std::make_shared<CourseOptions>();
  info->add_option("TRACK", *path, "track JSON file, or a CSV of points (x_mm,y_mm)")->required();
  add_field_options(*info, segment_rule_fields(), *rule);
  add_field_options(*info, course_option_fields(), *course);
  info->callback([&action, path, rule, course] {
    action = [path, rule, course] {
      Track t = load_track_file(*path, *rule, *course);
      for (const std::string& note : t.load_notes) log_to_stderr("track: warning: " + note);
      const std::string text = track_info_json(t).dump(2);
      std::printf("%s\n", text.c_str());
      return 0;
    };
  });
}

}  // namespace magnav::cli
