#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/track_route.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "tests/support/test_support.hpp"

namespace magnav::sim {
namespace {

Scenario junction_route() { return load_scenario_file(test::source_path("scenarios/junction-route.json")); }
ScenarioSpec junction_route_spec() {
  return load_scenario_spec_file(test::source_path("scenarios/junction-route.json"));
}

// The junction route with one value set, compiled.
Scenario junction_route_with(const std::string& path, const nlohmann::json& v) {
  ScenarioSpec sc = junction_route_spec();
  set_scenario_value(sc, path, v, {"test", path});
  return compile_scenario(sc);
}

// Where the axle went: its largest offsets to the right (the bypass) and to the left (the
// spur) of the main line, which runs along y = 0.
struct Excursion {
  double right_mm = 0, left_mm = 0, max_true_error_mm = 0;
};
Excursion excursion(const RunResult& r, double until_s) {
  const auto& t = *r.telemetry.column("t_s");
  const auto& y = *r.telemetry.column("y_mm");
  const auto& e = *r.telemetry.column("e_true_mm");
  Excursion out;
  for (std::size_t i = 0; i < t.size() && t[i] <= until_s; ++i) {
    out.right_mm = std::max(out.right_mm, -y[i]);
    out.left_mm = std::max(out.left_mm, y[i]);
    if (std::isfinite(e[i])) out.max_true_error_mm = std::max(out.max_true_error_mm, std::abs(e[i]));
  }
  return out;
}

// The route table's odometry at each tag is the tag's arc length along the scenario's
// route, less where the axle starts: the file's numbers are the route's, not guesses.
TEST(Junctions, TheRouteTablesTagPlacesAreTheRoutes) {
  const Scenario sc = junction_route();
  const fw::RouteParams& r = sc.spec.robot.firmware.route;
  const double axle_start = sc.spec.start_s_mm - sc.spec.robot.geometry.lookahead_mm;
  for (int k = 0; k < r.entries; ++k) {
    const auto tag = std::find_if(sc.track.tags.begin(), sc.track.tags.end(),
                                  [&](const TrackTag& t) { return t.id == static_cast<int>(r.tag_id[k]); });
    ASSERT_NE(tag, sc.track.tags.end()) << "tag " << r.tag_id[k] << " is not on the route";
    EXPECT_NEAR(r.tag_s_mm[k], tag->at_s_mm - axle_start, 0.01) << "tag " << r.tag_id[k];
  }
}

// The planned route through forks and a merge, by tags: onto the bypass (136 mm to the
// right), back onto the main line where it merges, onto the spur (to the left), and a stop
// near its end; every tag read, every route entry acted on, the error along the route small.
TEST(Junctions, ARobotFollowsItsPlannedRouteByTags) {
  const Scenario sc = junction_route();
  const RunResult r = run_scenario(sc);
  EXPECT_EQ(r.route_entries_done, sc.spec.robot.firmware.route.entries);
  EXPECT_EQ(r.tag_reads_missed, 0);
  EXPECT_GE(r.tag_passes, sc.spec.robot.firmware.route.entries);
  const Excursion x = excursion(r, 1e9);
  EXPECT_GT(x.right_mm, 120.0);  // along the bypass
  EXPECT_GT(x.left_mm, 80.0);    // onto the spur
  EXPECT_LT(x.max_true_error_mm, 15.0);
  // Stopped: the last second's travel is a creep, not the cruise.
  const auto& s = *r.telemetry.column("s_odom_mm");
  const auto& t = *r.telemetry.column("t_s");
  const std::size_t n = t.size(), back = static_cast<std::size_t>(200);
  ASSERT_GT(n, back);
  EXPECT_LT(std::abs(s[n - 1] - s[n - 1 - back]) / (t[n - 1] - t[n - 1 - back]), 20.0);
}

// Every tag read missed: the firmware notices each when its odometry has gone past the
// tag's place by the margin and acts on dead reckoning, and the route is still followed.
TEST(Junctions, MissedTagReadsAreActedOnByDeadReckoning) {
  const Scenario sc = junction_route_with("robot.tag_reader.miss_probability", 1.0);
  const RunResult r = run_scenario(sc);
  EXPECT_EQ(r.tag_reads_missed, r.tag_passes);
  EXPECT_EQ(r.route_entries_done, sc.spec.robot.firmware.route.entries);
  const Excursion x = excursion(r, 1e9);
  EXPECT_GT(x.right_mm, 120.0);
  EXPECT_GT(x.left_mm, 80.0);
  EXPECT_LT(x.max_true_error_mm, 20.0);
}

// A route table that keeps to the main line at every fork (its strip is the left one where
// the bypass forks right, the right one where the spur forks left): it never leaves it.
TEST(Junctions, ATableThatKeepsToTheMainLineAtEachForkNeverLeavesIt) {
  ScenarioSpec spec = junction_route_spec();
  spec.route.clear();
  spec.route_end_tag = 4;  // the main line's end
  fw::RouteParams& r = spec.robot.firmware.route;
  r.entries = 3;
  r.tag_id[0] = 1, r.action[0] = 1, r.tag_s_mm[0] = 300;
  r.tag_id[1] = 3, r.action[1] = 2, r.tag_s_mm[1] = 1800;
  r.tag_id[2] = 4, r.action[2] = 3, r.tag_s_mm[2] = 2400;
  const Scenario sc = compile_scenario(spec);
  const RunResult r2 = run_scenario(sc);
  const Excursion x = excursion(r2, 1e9);
  EXPECT_LT(x.right_mm, 15.0);
  EXPECT_LT(x.left_mm, 15.0);
}

}  // namespace
}  // namespace magnav::sim
