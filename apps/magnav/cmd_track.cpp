// magnav track info TRACK.json: the laid-out geometry as JSON on stdout.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "apps/magnav/commands.hpp"
#include "core/json_reader.hpp"
#include "core/track_json.hpp"

namespace magnav::cli {

CLI::Option* add_number_option(CLI::App& cmd, const std::string& name, double& into, const std::string& help,
                               const Bounds& bounds, bool show_default) {
  std::string flag = "--" + name;
  std::replace(flag.begin(), flag.end(), '_', '-');
  CLI::Option* o = cmd.add_option(flag, into, help);
  // The bounds' own words, as a JSON field and Python's keyword are told ("must be > 0 (got
  // -1)"); text that is no number is left to CLI11's conversion, which says so.
  if (bounds.gt || bounds.ge || bounds.lt || bounds.le) {
    const std::string range = bounds_text(bounds);
    o->check(CLI::Validator(
        [bounds](std::string& text) -> std::string {
          char* end = nullptr;
          const double v = std::strtod(text.c_str(), &end);
          if (end == text.c_str() || *end != '\0') return {};
          return bounds_violation(v, bounds);
        },
        range));
  }
  if (show_default) o->capture_default_str();
  return o;
}

void add_analysis_number_options(CLI::App& cmd, AnalysisOptions& options) {
  for (const AnalysisNumberOption& o : analysis_number_options()) {
    add_number_option(cmd, o.name, o.field(options), o.help, o.bounds, o.show_default);
  }
}

void add_segment_options(CLI::App& cmd, SegmentRule& r) {
  for (const SegmentRuleOption& o : kSegmentRuleOptions)
    add_number_option(cmd, o.name, r.*o.field, o.help, o.bounds, true);
}

void add_course_options(CLI::App& cmd, CourseOptions& c) {
  cmd.add_flag("--closed", c.closed, "a CSV course is a loop, though its last point is not its first");
  cmd.add_option_function<double>(
         "--line-width-mm", [&c](double w) { c.line_width_mm = w; },
         "the line's width (a JSON track's own line_width_mm otherwise, 15 for a CSV course)")
      ->check(CLI::PositiveNumber);
}

void add_track_command(CLI::App& app, Action& action) {
  CLI::App* track = app.add_subcommand("track", "Inspect track files");
  track->require_subcommand(1);
  CLI::App* info = track->add_subcommand(
      "info", "Print a track's length, pieces and regions (or the segments found from its curvature) as JSON");
  auto path = std::make_shared<std::string>();
  auto rule = std::make_shared<SegmentRule>();
  auto course = std::make_shared<CourseOptions>();
  info->add_option("TRACK", *path, "track JSON file, or a CSV of points (x_mm,y_mm)")->required();
  add_segment_options(*info, *rule);
  add_course_options(*info, *course);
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
