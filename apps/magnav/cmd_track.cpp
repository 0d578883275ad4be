// magnav track info TRACK.json: the laid-out geometry as JSON on stdout.
#include <cstdio>
#include <memory>
#include <string>

#include "apps/magnav/commands.hpp"
#include "core/track_crossings.hpp"
#include "core/track_json.hpp"

namespace magnav::cli {

void add_segment_options(CLI::App& cmd, SegmentRule& r) {
  const std::string on = " (a track that declares no regions, segmented from its curvature)";
  cmd.add_option("--segment-corner-turn-deg", r.corner_turn_deg, "a corner turns at least this much ..." + on)
      ->check(CLI::Range(1.0, 180.0))->capture_default_str();
  cmd.add_option("--segment-corner-length-mm", r.corner_length_mm, "... within this length")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd.add_option("--segment-corner-before-mm", r.corner_before_mm, "a corner's segment starts this far before its turn")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd.add_option("--segment-corner-after-mm", r.corner_after_mm, "... and ends this far after it (where the overshoot is)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd.add_option("--segment-straight-radius-mm", r.straight_radius_mm, "bending less tightly than this radius is straight")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd.add_option("--segment-curve-turn-deg", r.curve_turn_deg, "a curve turns at least this much in all, else it is part of the straight")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd.add_option("--segment-window-mm", r.window_mm, "the curvature is averaged over this length (a course's point spacing and noise)")
      ->check(CLI::PositiveNumber)->capture_default_str();
}

void add_track_command(CLI::App& app, Action& action) {
  CLI::App* track = app.add_subcommand("track", "Inspect track files");
  track->require_subcommand(1);
  CLI::App* info = track->add_subcommand("info", "Print a track's length, pieces and regions (or the segments found from its curvature) as JSON");
  auto path = std::make_shared<std::string>();
  auto rule = std::make_shared<SegmentRule>();
  info->add_option("TRACK", *path, "track JSON file, or a CSV of points (x_mm,y_mm)")->required();
  add_segment_options(*info, *rule);
  info->callback([&action, path, rule] {
    action = [path, rule] {
      Track t = load_track_file(*path, *rule);
      for (const std::string& note : t.load_notes) log_to_stderr("track: warning: " + note);
      nlohmann::json summary = track_info_json(t);
      nlohmann::json crossings = nlohmann::json::array();
      for (const TrackCrossing& c : find_track_crossings(t)) {
        crossings.push_back({{"x_mm", c.at.x_mm}, {"y_mm", c.at.y_mm}, {"s_first_mm", c.s_first_mm}, {"s_second_mm", c.s_second_mm}});
      }
      summary["crossings"] = crossings;
      std::string text = summary.dump(2);
      std::printf("%s\n", text.c_str());
      return 0;
    };
  });
}

}  // namespace magnav::cli
