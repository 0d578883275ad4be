// A user's own course through the magnav program, as a user runs it: a CSV of points
// segmented from its curvature (track info shows the segments, the --segment-* options move
// them), a pose log with no clock analysed by distance, and the notes and refusals a bad
// course gets.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_support.hpp"

namespace magnav {
namespace {

using test::run_magnav;

const std::string kCourse = test::source_path("tests/fixtures/competition-course.csv");

std::string quoted(const std::string& s) { return "'" + s + "'"; }

TEST(CliCourses, TrackInfoShowsTheSegmentsFoundFromTheCurvatureAndTheOptionsMoveThem) {
  const auto r = run_magnav("track info " + quoted(kCourse));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["regions_from"], "curvature");
  std::string kinds;
  for (const auto& region : j["regions"]) kinds += region["kind"].get<std::string>().substr(0, 2) + " ";
  EXPECT_EQ(kinds, "st co st cu cu st cu st co st cu st ") << j["regions"].dump(1);
  EXPECT_EQ(j["regions"][1]["direction"], "left");
  EXPECT_EQ(j["regions"][8]["direction"], "right");
  EXPECT_NEAR(j["regions"][6]["radius_mm"].get<double>(), 150, 7.5) << "the hairpin";
  EXPECT_TRUE(j["crossings"].empty());
  // A corner's window after its turn is an option: 400 mm in, 100 mm after it.
  const auto shorter = run_magnav("track info " + quoted(kCourse) + " --segment-corner-after-mm 100");
  ASSERT_EQ(shorter.exit_code, 0) << shorter.err;
  EXPECT_NEAR(nlohmann::json::parse(shorter.out)["regions"][1]["s_end_mm"].get<double>(), 500, 0.5);
  const auto bad = run_magnav("track info " + quoted(kCourse) + " --segment-window-mm -3");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--segment-window-mm"), std::string::npos) << bad.err;
}

TEST(CliCourses, APoseLogWithoutAClockIsAnalysedByDistance) {
  test::TempDir dir;
  // docs/cli.md's example: the fixture run on the fixture course.
  const auto fixture = run_magnav("analyze " + quoted(test::source_path("tests/fixtures/competition-run.csv")) +
                                  " --track " + quoted(kCourse) + " --out " + quoted(dir.file("fixture")));
  ASSERT_EQ(fixture.exit_code, 0) << fixture.err;
  const auto f = nlohmann::json::parse(test::slurp(dir.file("fixture/metrics.json")));
  EXPECT_EQ(f["status"], "completed");
  EXPECT_EQ(f["weighting"], "distance");
  EXPECT_EQ(f["segments"].size(), 12u);
  // Every 15 mm along the course's first straight and into its first corner, 2 mm left.
  std::string csv = "x_mm,y_mm\n";
  for (int x = 0; x <= 400; x += 15) csv += std::to_string(x) + ",2\n";
  for (int y = 15; y <= 300; y += 15) csv += "398," + std::to_string(y) + "\n";
  const std::string log = dir.write("robot.csv", csv);
  const auto r = run_magnav("analyze " + quoted(log) + " --track " + quoted(kCourse) + " --out " +
                            quoted(dir.file("out")) + " --completion-tolerance-mm 4000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("robot.csv: no clock (t_s): weighted by the distance travelled"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("| Weighting | distance travelled |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| Overall IAE | N/A (no clock) |"), std::string::npos) << r.out;
  const auto m = nlohmann::json::parse(test::slurp(dir.file("out/metrics.json")));
  EXPECT_EQ(m["weighting"], "distance");
  EXPECT_EQ(m["regions_from"], "curvature");
  EXPECT_EQ(m["segment_rule"]["corner_turn_deg"], 45.0);
  EXPECT_TRUE(m["duration_s"].is_null());
  EXPECT_TRUE(m["overall"]["iae_mm_s"].is_null());
  EXPECT_NEAR(m["overall"]["max_abs_mm"].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(m["segments"][1]["kind"], "corner");
  EXPECT_EQ(m["segments"][1]["turn_deg"], 90.0);
  EXPECT_EQ(m["projection"]["off_perpendicular"], 0);
  EXPECT_NE(test::slurp(dir.file("out/regions.md")).find("found from the track's curvature"), std::string::npos);
  EXPECT_EQ(test::slurp(dir.file("out/deviation.csv")).rfind("t_s,lap,s_mm,e_mm,heading_err_rad,region\n,0,", 0), 0u)
      << "no time in deviation.csv";
  // A window of time is refused for it, in one line naming the file.
  const auto trimmed = run_magnav("analyze " + quoted(log) + " --track " + quoted(kCourse) + " --t-start 1");
  EXPECT_EQ(trimmed.exit_code, 2);
  EXPECT_NE(trimmed.err.find(log + ": --t-start/--t-end need a clock"), std::string::npos) << trimmed.err;
}

// The issue's robot that rolls back before it drives off, as analyze reports it.
TEST(CliCourses, ARobotBackingUpIsScoredAtItsTrueOffsetAndItsSamplesBehindTheStartLeftOut) {
  test::TempDir dir;
  const std::string track = dir.write("line.json", R"({"name": "line", "start": {"x_mm": 0, "y_mm": 0},
      "pieces": [{"kind": "straight", "length_mm": 2000}]})");
  std::string csv = "t_s,x_mm,y_mm\n";
  int i = 0, behind = 0;
  const auto add = [&](double x) {
    csv += std::to_string(0.015 * i++) + "," + std::to_string(x) + ",1\n";
    behind += x < 0;
  };
  for (int k = 0; k < 67; ++k) add(30);
  for (int k = 1; k <= 47; ++k) add(30 - 140 * (1 - std::cos(M_PI * k / 47.0)) / 2);
  for (int k = 0; k < 33; ++k) add(-110);
  for (double x = -110; x < 1900;) add(x = std::min(1900.0, x + 12));
  const auto r = run_magnav("analyze " + quoted(dir.write("back.csv", csv)) + " --track " + quoted(track) + " --out " +
                            quoted(dir.file("out")) + " --completion-tolerance-mm 150");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(test::slurp(dir.file("out/metrics.json")));
  EXPECT_NEAR(m["overall"]["max_abs_mm"].get<double>(), 1.0, 0.05);
  EXPECT_EQ(m["outside"]["before_start"], behind);
  EXPECT_EQ(m["projection"]["off_perpendicular"], 0);
  EXPECT_NE(r.err.find(std::to_string(behind) + " behind the start"), std::string::npos) << r.err;
}

TEST(CliCourses, ABadCourseIsRefusedOrMendedInOneLine) {
  test::TempDir dir;
  const std::string log =
      dir.write("log.csv", "x_mm,y_mm\n0,1\n10,1\n20,1\n30,1\n40,1\n50,1\n60,1\n70,1\n80,1\n90,1\n100,1\n");
  const std::string one = dir.write("one.csv", "x_mm,y_mm\n0,0\n0,0\n");
  const auto refused =
      run_magnav("analyze " + quoted(log) + " --track " + quoted(one) + " --out " + quoted(dir.file("no")));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.err, "magnav: " + one + ": a track of points needs at least two distinct points (got 1 of 2)\n");
  EXPECT_FALSE(std::filesystem::exists(dir.file("no"))) << "nothing written";
  const std::string repeated = dir.write("rep.csv", "x_mm,y_mm\n0,0\n50,0\n50,0\n100,0\n");
  const auto mended = run_magnav("analyze " + quoted(log) + " --track " + quoted(repeated));
  ASSERT_EQ(mended.exit_code, 0) << mended.err;
  EXPECT_NE(mended.err.find("warning: " + repeated + ": point 3 repeats the one before it (dropped)"),
            std::string::npos)
      << mended.err;
  const std::string bow = dir.write("bow.csv", "x_mm,y_mm\n0,0\n400,400\n400,0\n0,400\n");
  const auto crossing = run_magnav("track info " + quoted(bow));
  ASSERT_EQ(crossing.exit_code, 0) << crossing.err;
  EXPECT_EQ(nlohmann::json::parse(crossing.out)["crossings"].size(), 1u);
  const std::string bow_log =
      dir.write("bow-log.csv", "x_mm,y_mm\n0,1\n10,11\n20,21\n30,31\n40,41\n50,51\n60,61\n70,71\n80,81\n90,91\n");
  const auto noted =
      run_magnav("analyze " + quoted(bow_log) + " --track " + quoted(bow) + " --completion-tolerance-mm 3000");
  ASSERT_EQ(noted.exit_code, 0) << noted.err;
  EXPECT_NE(noted.err.find(bow + ": note: the line crosses itself at (200, 200) mm"), std::string::npos) << noted.err;
}

TEST(CliLogs, LogInfoSaysWhatALogHoldsAndWhatAnalyzeReads) {
  test::TempDir dir;
  const std::string log = dir.write("robot.csv", "# from a spreadsheet\nt_s;x_m;y_m;speed\n0,0;1,5;0;3\n0,5;1,6;0;3\n");
  const auto r = run_magnav("log info " + quoted(log));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "telemetry CSV");
  EXPECT_EQ(j["rows"], 2);
  EXPECT_EQ(j["t_end_s"], 0.5);
  ASSERT_EQ(j["columns"].size(), 4u);
  EXPECT_EQ(j["columns"][1], nlohmann::json({{"name", "x_m"}, {"read_as", "x_mm"}, {"read_by_analyze", true}}));
  EXPECT_EQ(j["columns"][3], nlohmann::json({{"name", "speed"}, {"read_as", "speed"}, {"read_by_analyze", false}}));
  const auto bag = run_magnav("log info " + quoted(dir.write("run.mcap", std::string("\x89MCAP0\r\n", 8))));
  EXPECT_EQ(bag.exit_code, 2);
  EXPECT_NE(bag.err.find("truncated"), std::string::npos) << bag.err;
  EXPECT_EQ(bag.err.find('\n'), bag.err.size() - 1) << "one line";
}

}  // namespace
}  // namespace magnav
