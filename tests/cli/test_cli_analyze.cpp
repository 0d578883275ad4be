#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/format.hpp"
#include "core/track_file.hpp"
#include "tests/support/cli_support.hpp"
#include "tests/support/synthetic_log.hpp"

namespace magnav {
namespace {

using test::run_magnav;

class CliAnalyze : public ::testing::Test {
 protected:
  void SetUp() override {
    track_path = test::source_path("scenarios/tracks/paper.json");
    Track track = load_track_file(track_path);
    test::SyntheticLog ok;
    ok.e_true = [](double s, double) { return s > 400 && s < 420 ? 9.0 : 0.5; };
    ok.pitch_deg = [](double t) { return 0.3 * std::sin(t); };
    write_telemetry_csv(dir.file("magnetic.csv"), make_log(track, ok));
    test::SyntheticLog ir;
    ir.s_end_mm = 812;
    ir.e_true = [](double s, double) { return 2 * std::sin(s / 60); };
    write_telemetry_csv(dir.file("ir.csv"), make_log(track, ir));
    test::SyntheticLog posed;
    posed.pose = true;
    write_telemetry_csv(dir.file("posed.csv"), make_log(track, posed));
  }
  test::TempDir dir;
  std::string track_path;
};

TEST_F(CliAnalyze, TwoRunsGiveTwoMetricsFilesAndTheTable) {
  auto r = run_magnav("analyze '" + dir.file("ir.csv") + "' '" + dir.file("magnetic.csv") + "' --track '" + track_path +
                      "' --name 'IR Optical (Control)' --name 'Magnetic (Proposed)' --out '" + dir.file("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Aborted at 812 mm"), std::string::npos) << r.out;
  for (const char* f :
       {"ir-optical-control/metrics.json", "magnetic-proposed/metrics.json", "table1.md", "table1.csv", "table1.tex"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file("out/") + f)) << f;
  }
  auto m = nlohmann::json::parse(test::slurp(dir.file("out/magnetic-proposed/metrics.json")));
  // The keys other tools rely on.
  for (const char* ptr : {"/status",
                          "/distance_mm",
                          "/track_length_mm",
                          "/error_channel",
                          "/overall/rmse_mm",
                          "/overall/iae_mm_s",
                          "/overall/max_abs_mm",
                          "/by_kind/straight/max_abs_mm",
                          "/by_kind/turn90/max_abs_mm",
                          "/by_kind/light_zone/max_abs_mm",
                          "/by_kind/curve/steady_state_mm",
                          "/pitch/std_deg",
                          "/segments/0/name",
                          "/segments/0/kind",
                          "/segments/0/s_start_mm",
                          "/segments/0/s_end_mm",
                          "/segments/0/max_abs_mm",
                          "/segments/0/rmse_mm",
                          "/segments/0/mean_abs_mm",
                          "/schema_version",
                          "/inputs/telemetry"}) {
    EXPECT_TRUE(m.contains(nlohmann::json::json_pointer(ptr))) << ptr;
  }
  EXPECT_EQ(m["status"], "completed");
  EXPECT_NEAR(m["by_kind"]["turn90"]["max_abs_mm"].get<double>(), 9.0, 1e-9);  // the synthetic bump
}

TEST_F(CliAnalyze, SingleRunWritesMetricsJsonAtTheTop) {
  auto r = run_magnav("analyze '" + dir.file("magnetic.csv") + "' --track '" + track_path + "' --out '" +
                      dir.file("one") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("one/metrics.json")));
  // regions.csv: each segment's range as two numbers, those of metrics.json's segments.
  const auto m = nlohmann::json::parse(test::slurp(dir.file("one/metrics.json")));
  std::istringstream csv(test::slurp(dir.file("one/regions.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("region,kind,lap,s_start_mm,s_end_mm,samples,", 0), 0u) << line;
  for (const auto& seg : m["segments"]) {
    ASSERT_TRUE(std::getline(csv, line));
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    ASSERT_GE(cells.size(), 5u) << line;
    EXPECT_EQ(cells[0], seg["name"].get<std::string>());
    EXPECT_NEAR(std::stod(cells[3]), seg["s_start_mm"].get<double>(), 0.5) << line;
    EXPECT_NEAR(std::stod(cells[4]), seg["s_end_mm"].get<double>(), 0.5) << line;
  }
}

// A robot's own log: its names mapped by --rename, metres and milliseconds converted; the
// run folder gets the per-region table and the per-sample deviations.
TEST_F(CliAnalyze, ARobotsOwnNamesAndUnitsThroughRenameAndTheRunFolder) {
  const TelemetryTable posed = read_telemetry_csv(dir.file("posed.csv"));
  std::string csv = "time_ms,pos_x,pos_y\n";
  for (std::size_t i = 0; i < posed.rows(); ++i) {
    csv += std::to_string(posed.columns[0][i] * 1000) + "," + std::to_string((*posed.column("sx_mm"))[i] / 1000) + "," +
           std::to_string((*posed.column("sy_mm"))[i] / 1000) + "\n";
  }
  const std::string log = dir.write("robot.csv", csv);
  const std::string renames = " --rename t_ms=time_ms --rename sx_m=pos_x --rename sy_m=pos_y";
  auto r =
      run_magnav("analyze '" + log + "' --track '" + track_path + "'" + renames + " --out '" + dir.file("own") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(test::slurp(dir.file("own/metrics.json")));
  EXPECT_EQ(m["status"], "completed");
  EXPECT_EQ(m["s_source"], "pose");
  EXPECT_LT(m["overall"]["max_abs_mm"].get<double>(), 0.01) << "the synthetic robot sits on the line";
  EXPECT_EQ(m["outside"]["before_start"], 0);
  EXPECT_EQ(m["options"]["start_distance_mm"], 100.0);
  EXPECT_NE(test::slurp(dir.file("own/regions.md")).find("| straight A | straight |"), std::string::npos);
  const std::string dev = test::slurp(dir.file("own/deviation.csv"));
  EXPECT_EQ(dev.rfind("t_s,lap,s_mm,e_mm,heading_err_rad,region\n", 0), 0u);
  EXPECT_NE(dev.find(",turn 1\n"), std::string::npos);
  // Without the renames the log has no column analyze knows: refused in one line naming the file.
  auto bare = run_magnav("analyze '" + log + "' --track '" + track_path + "'");
  EXPECT_EQ(bare.exit_code, 2);
  EXPECT_NE(bare.err.find(log + ": no error channel: need a pose (x_mm, y_mm), e_true_mm or e_est_mm"),
            std::string::npos)
      << bare.err;
  // A --name count that does not match the logs, in words.
  auto names = run_magnav("analyze '" + log + "' '" + log + "' --track '" + track_path + "' --name one");
  EXPECT_EQ(names.exit_code, 2);
  EXPECT_NE(names.err.find("--name given 1 time for 2 logs"), std::string::npos) << names.err;
  // A header with every column it needs and no row under it: told so, not that a channel is missing.
  dir.write("header-only.csv", "t_s,sx_mm,sy_mm,e_est_mm\n");
  auto empty = run_magnav("analyze '" + dir.file("header-only.csv") + "' --track '" + track_path + "'");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("header-only.csv: no rows after the header: the log is empty"), std::string::npos)
      << empty.err;
  auto typo = run_magnav("analyze '" + log + "' --track '" + track_path + "' --rename t_ms");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("--rename t_ms: expected NEW=OLD"), std::string::npos) << typo.err;
  // Every gate is an option, its default in the help.
  const std::string help = run_magnav("analyze --help").out;
  for (const char* o : {"--lost-threshold-mm", "--lost-time-s", "--completion-tolerance-mm", "--distance-gate-mm",
                        "--heading-gate-deg", "--start-distance-mm", "--t-start", "--t-end", "--rename",
                        "--lost-distance-mm", "--max-speed-mm-s", "--segment-corner-turn-deg",
                        "--segment-corner-length-mm", "--segment-corner-before-mm", "--segment-corner-after-mm",
                        "--segment-straight-radius-mm", "--segment-curve-turn-deg", "--segment-window-mm"}) {
    EXPECT_NE(help.find(o), std::string::npos) << o;
  }
  EXPECT_NE(help.find("--start-distance-mm FLOAT:>= 0=100"), std::string::npos) << help;
}

TEST_F(CliAnalyze, BadInputExits2AndWritesNothing) {
  std::string bad = dir.write("bad.csv", "t_s,e_true_mm\n0,1\n0.005,x\n");
  auto r = run_magnav("analyze '" + dir.file("magnetic.csv") + "' '" + bad + "' --track '" + track_path + "' --out '" +
                      dir.file("never") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad + ":3:7: non-numeric value 'x'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("never")));

  std::string eight = test::source_path("scenarios/tracks/figure-eight.json");
  auto mismatch = run_magnav("analyze '" + dir.file("posed.csv") + "' --track '" + eight + "'");
  EXPECT_EQ(mismatch.exit_code, 2);
  EXPECT_NE(mismatch.err.find("is this the right track?"), std::string::npos) << mismatch.err;

  EXPECT_EQ(run_magnav("analyze '" + dir.file("magnetic.csv") + "'").exit_code, 2);  // no --track
  EXPECT_EQ(run_magnav("analyze /nonexistent.csv --track '" + track_path + "'").exit_code, 2);
  EXPECT_EQ(run_magnav("analyze '" + dir.file("ir.csv") + "' --track '" + track_path + "' --name a --name b").exit_code,
            2);
  EXPECT_EQ(run_magnav("analyze '" + dir.file("ir.csv") + "' --track '" + track_path + "' --channel guess").exit_code,
            2);
}

TEST_F(CliAnalyze, ReportRefusesWhatItCannotShowAndWritesNothing) {
  // A good run folder, then each refusal: exit 2, one line naming the folder or file, no page.
  ASSERT_EQ(run_magnav("analyze '" + dir.file("magnetic.csv") + "' --track '" + track_path + "' --out '" +
                       dir.file("run") + "'")
                .exit_code,
            0);
  const std::string page = dir.file("page.html");
  std::filesystem::create_directory(dir.file("empty"));
  std::filesystem::create_directory(dir.file("broken"));
  dir.write("broken/metrics.json", "{");
  const struct {
    std::string args, says;
  } refused[] = {
      {"'" + dir.file("nowhere") + "'", dir.file("nowhere") + ": not a folder"},
      {"'" + dir.file("empty") + "'", dir.file("empty") + ": no metrics.json here or in its folders"},
      {"'" + dir.file("broken") + "'", dir.file("broken") + "/metrics.json:1:2: invalid JSON"},
      {"'" + dir.file("run") + "' --name a --name b", "report: --name given 2 times for 1 run"},
      {"'" + dir.file("run") + "' --video '" + dir.file("none.mp4") + "'",
       dir.file("none.mp4") + ": --video: no such file"},
      {"'" + dir.file("run") + "' --limits '" + dir.file("none.json") + "'", dir.file("none.json")},
  };
  for (const auto& k : refused) {
    auto r = run_magnav("report " + k.args + " --out '" + page + "'");
    EXPECT_EQ(r.exit_code, 2) << k.args;
    EXPECT_NE(r.err.find(k.says), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(page)) << k.args;
  }
  auto ok = run_magnav("report '" + dir.file("run") + "' --out '" + page + "'");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(std::filesystem::exists(page));
}

TEST_F(CliAnalyze, CheckExitCodes) {
  ASSERT_EQ(run_magnav("analyze '" + dir.file("magnetic.csv") + "' --track '" + track_path + "' --out '" +
                       dir.file("m") + "'")
                .exit_code,
            0);
  std::string metrics = dir.file("m/metrics.json");
  std::string pass = dir.write("pass.json", R"({"limits": [{"path": "status", "equals": "completed"},
                                                 {"path": "overall.rmse_mm", "max": 5}]})");
  std::string fail = dir.write("fail.json", R"({"limits": [{"path": "overall.rmse_mm", "max": 0.1},
                                                 {"path": "by_kind.turn90.max_abs_mm", "max": 1}]})");
  std::string typo = dir.write("typo.json", R"({"limits": [{"path": "overall.rmse", "max": 5}]})");
  auto ok = run_magnav("check '" + metrics + "' --limits '" + pass + "'");
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  auto bad = run_magnav("check '" + metrics + "' --limits '" + fail + "'");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.out.find("FAIL overall.rmse_mm"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("FAIL by_kind.turn90.max_abs_mm = 9 > max 1"), std::string::npos) << bad.out;
  auto t = run_magnav("check '" + metrics + "' --limits '" + typo + "'");
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find(typo + ": /limits/0/path"), std::string::npos) << t.err;
  EXPECT_EQ(run_magnav("check '" + metrics + "' --limits /nonexistent.json").exit_code, 2);
}

// Figures and a video of a log through the program, as a CI job would run them.
TEST_F(CliAnalyze, FiguresAndAVideoOfALog) {
  auto r = run_magnav("analyze '" + dir.file("posed.csv") + "' --track '" + track_path + "' --figures --out '" +
                      dir.file("f") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"error-vs-distance.png", "error-vs-distance.svg", "overlay.png", "overlay.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file("f/") + f)) << f;
  }
  EXPECT_NE(r.err.find("no pitch figure"), std::string::npos) << r.err;
  auto bad = run_magnav("analyze '" + dir.file("magnetic.csv") + "' --track '" + track_path +
                        "' --figure overlay --out '" + dir.file("g") + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("magnetic.csv: an overlay needs a pose"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("g")));
  EXPECT_EQ(run_magnav("analyze '" + dir.file("posed.csv") + "' --track '" + track_path + "' --figures").exit_code, 2)
      << "figures need --out";
  auto v = run_magnav("video '" + dir.file("posed.csv") + "' --track '" + track_path + "' --out '" + dir.file("v.mp4") +
                      "' --size 160x120 --fps 5 --max-seconds 1 --msaa 1");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("6 frames of 160x120"), std::string::npos) << v.out;
  auto no_track = run_magnav("video '" + dir.file("posed.csv") + "' --out '" + dir.file("w.mp4") + "'");
  EXPECT_EQ(no_track.exit_code, 2);
  EXPECT_NE(no_track.err.find("a log needs --track"), std::string::npos) << no_track.err;
}

// The count an XPath expression gives over a file, read by a real XML parser (xmllint).
int xpath_count(const std::string& file, const std::string& xpath) {
  test::TempDir tmp;
  const std::string cmd = "xmllint --xpath 'count(" + xpath + ")' '" + file + "' > '" + tmp.file("n") + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) return -1;
  return std::stoi(test::slurp(tmp.file("n")));
}

// CI reports: JUnit XML a parser reads with the right counts, a Markdown table, and a
// baseline that catches a regression beyond the tolerance and passes one within it.
TEST_F(CliAnalyze, CheckWritesJunitAndMarkdownAndComparesWithABaseline) {
  // Two runs of the same robot: the later one 3 % worse at the turn, the other 40 %. The
  // overshoot stays inside turn 1's window (354-554 mm).
  constexpr double kPi = 3.14159265358979323846;
  test::SyntheticLog base, slightly, much;
  base.e_true = [](double s, double) { return s > 404 && s < 530 ? 7.0 * std::sin(kPi * (s - 404) / 126) : 0.5; };
  slightly.e_true = [](double s, double) { return s > 404 && s < 530 ? 7.21 * std::sin(kPi * (s - 404) / 126) : 0.5; };
  much.e_true = [](double s, double) { return s > 404 && s < 530 ? 9.8 * std::sin(kPi * (s - 404) / 126) : 0.5; };
  const Track track = load_track_file(track_path);
  for (const auto& [name, spec] : {std::pair{"base", base}, std::pair{"slightly", slightly}, std::pair{"much", much}}) {
    write_telemetry_csv(dir.file(std::string(name) + ".csv"), make_log(track, spec));
    ASSERT_EQ(run_magnav("analyze '" + dir.file(std::string(name) + ".csv") + "' --track '" + track_path + "' --out '" +
                         dir.file(name) + "'")
                  .exit_code,
              0);
  }
  const std::string limits = dir.write("l.json", R"({"limits": [{"path": "status", "equals": "completed"},
      {"path": "by_kind.turn90.max_abs_mm", "max": 9}, {"path": "overall.rmse_mm", "max": 0.1}]})");
  const auto check = [&](const std::string& run, const std::string& extra) {
    return run_magnav("check '" + dir.file(run + "/metrics.json") + "' --limits '" + limits + "' --baseline '" +
                      dir.file("base/metrics.json") + "' --max-regression-pct 5 --junit '" + dir.file(run + ".xml") +
                      "' --markdown '" + dir.file(run + ".md") + "'" + extra);
  };
  // Within 5 %: the baseline passes; the RMSE limit (0.1) fails on its own.
  const auto ok = check("slightly", "");
  EXPECT_EQ(ok.exit_code, 1) << ok.out;
  const std::string ok_xml = dir.file("slightly.xml");
  EXPECT_EQ(xpath_count(ok_xml, "//testsuite"), 2);
  EXPECT_EQ(xpath_count(ok_xml, "//testsuite[1]/testcase"), 3);
  EXPECT_EQ(xpath_count(ok_xml, "//testcase/failure"), 1);
  EXPECT_EQ(xpath_count(ok_xml, "//testcase[failure]/@name[contains(., 'overall.rmse_mm')]"), 1);
  EXPECT_EQ(xpath_count(ok_xml, "/testsuites[@failures='1']"), 1);
  const std::string ok_md = test::slurp(dir.file("slightly.md"));
  EXPECT_NE(ok_md.find("| `by_kind.turn90.max_abs_mm` | <= 9 |"), std::string::npos) << ok_md;
  EXPECT_NE(ok_md.find("+3.0 % | ✓ |"), std::string::npos) << ok_md;
  EXPECT_NE(ok_md.find("**Failed**: 1 of"), std::string::npos) << ok_md;
  // 40 % worse at the turn: the baseline catches it, and the 9 mm limit too.
  const auto bad = check("much", "");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.out.find("FAIL by_kind.turn90.max_abs_mm = 9.79997 (+40.0 %), worse than the baseline's"),
            std::string::npos)
      << bad.out;
  // The turn, the run's max, its RMSE and IAE got worse; nothing else did.
  EXPECT_EQ(xpath_count(dir.file("much.xml"), "//testsuite[2]/testcase[failure]"), 4);
  EXPECT_EQ(xpath_count(dir.file("much.xml"), "//testsuite[2]/testcase[@name='by_kind.straight.max_abs_mm'][failure]"),
            0);
  // The baseline alone, for the run that is within it: exit 0.
  const auto base_only = run_magnav("check '" + dir.file("slightly/metrics.json") + "' --baseline '" +
                                    dir.file("base/metrics.json") + "' --max-regression-pct 5");
  EXPECT_EQ(base_only.exit_code, 0) << base_only.out;
  EXPECT_EQ(run_magnav("check '" + dir.file("slightly/metrics.json") + "'").exit_code, 2) << "nothing to check against";
}

}  // namespace
}  // namespace magnav

namespace magnav {
namespace {

TEST(CliSimulate, WritesTheThreeFilesDeterministically) {
  test::TempDir dir;
  std::string sc = test::source_path("scenarios/paper-magnetic.json");
  auto a = test::run_magnav("simulate '" + sc + "' --seed 3 --out '" + dir.file("a") + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  auto b = test::run_magnav("simulate '" + sc + "' --seed 3 --out '" + dir.file("b") + "'");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  for (const char* f : {"telemetry.csv", "trace.json"}) {
    EXPECT_EQ(test::slurp(dir.file("a/") + f), test::slurp(dir.file("b/") + f)) << f;
  }
  auto m = nlohmann::json::parse(test::slurp(dir.file("a/metrics.json")));
  EXPECT_EQ(m["status"], "completed");
  EXPECT_EQ(m["simulation"]["seed"], 3);
  // One line: the status once, the RMSE as metrics.json's to 0.01 mm.
  const std::string rmse = format("RMSE %.2f mm", m["overall"]["rmse_mm"].get<double>());
  EXPECT_NE(a.out.find("paper-magnetic: completed after "), std::string::npos) << a.out;
  EXPECT_NE(a.out.find(rmse + "\n"), std::string::npos) << a.out;
  EXPECT_EQ(a.out.find("completed, completed"), std::string::npos) << a.out;
  auto trace = nlohmann::json::parse(test::slurp(dir.file("a/trace.json")));
  EXPECT_GT(trace["spans"].size(), 10u);
  // The telemetry reads back through the same reader users' logs go through.
  EXPECT_GT(read_telemetry_csv(dir.file("a/telemetry.csv")).rows(), 3000u);
}

// A junction run simulated: its metrics.json says which branches were planned and driven.
// A log on a junction track given to analyze is refused (it would be scored along the main
// line), naming the track, with nothing written.
// A junction run's log analysed as a user's: scored along the branches it drove (found from
// its pose), the plan compared with them, per-junction and per-branch figures; a log
// without a pose needs the plan; --route on a track without junctions is refused.
TEST(CliJunctions, ALogIsScoredAlongTheRouteItDrove) {
  test::TempDir dir;
  auto r = test::run_magnav("simulate '" + test::source_path("scenarios/junction-route.json") + "' --out '" +
                            dir.file("j") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto sim = nlohmann::json::parse(test::slurp(dir.file("j/metrics.json")));
  EXPECT_EQ(sim["route"]["planned"], nlohmann::json({"bypass", "spur"}));
  EXPECT_EQ(sim["route"]["taken"], nlohmann::json({"bypass", "spur"}));
  EXPECT_EQ(sim["route"]["as_planned"], true);
  const std::string track = test::source_path("scenarios/tracks/junctions.json");
  const std::string log = dir.file("j/telemetry.csv");
  const std::string analyze = "analyze '" + log + "' --track '" + track + "' --route-end-tag 5 ";

  auto a = test::run_magnav(analyze + "--route bypass,spur --figure overlay --out '" + dir.file("a") + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.err.find("scored along junctions via bypass, spur to tag 5"), std::string::npos) << a.err;
  const auto m = nlohmann::json::parse(test::slurp(dir.file("a/metrics.json")));
  EXPECT_EQ(m["route"], sim["route"]);
  EXPECT_EQ(m["status"], "completed");
  // The same samples along the same route: the simulator's figures, to the log's rounding.
  EXPECT_NEAR(m["overall"]["rmse_mm"].get<double>(), sim["overall"]["rmse_mm"].get<double>(),
              0.01 * sim["overall"]["rmse_mm"].get<double>());
  double junction_max = 0.0;
  int junctions = 0, branches = 0;
  for (const auto& seg : m["segments"]) {
    if (seg["kind"] == "junction") junction_max = std::max(junction_max, seg["max_abs_mm"].get<double>()), ++junctions;
    branches += seg["kind"] == "branch";
  }
  EXPECT_EQ(junctions, 3);  // the bypass's fork and merge, the spur's fork
  EXPECT_EQ(branches, 2);
  EXPECT_DOUBLE_EQ(m["by_kind"]["junction"]["max_abs_mm"].get<double>(), junction_max);
  EXPECT_NE(test::slurp(dir.file("a/deviation.csv")).find(",branch bypass\n"), std::string::npos);
  // The overlay draws the route over the whole floor: the main line and both branches pale
  // beneath it, the junctions named.
  const std::string overlay = test::slurp(dir.file("a/overlay.svg"));
  std::size_t pale = 0;
  for (std::size_t at = overlay.find("stroke=\"#d7d7d7\""); at != std::string::npos;
       at = overlay.find("stroke=\"#d7d7d7\"", at + 1))
    ++pale;
  EXPECT_EQ(pale, 3u);
  EXPECT_NE(overlay.find(">fork bypass<"), std::string::npos);

  // A HAL stream of a run with tags is refused (its tag reads are not in the stream).
  auto hal = test::run_magnav("simulate '" + test::source_path("scenarios/junction-route.json") +
                              "' --record-hal --out '" + dir.file("h") + "'");
  EXPECT_EQ(hal.exit_code, 2);
  EXPECT_NE(hal.err.find("--record-hal: the scenario's track has RFID tags"), std::string::npos) << hal.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("h")));

  // A video of the junction log is made (its HUD measures along the route driven).
  auto video = test::run_magnav("video '" + log + "' --track '" + track + "' --size 320x180 --max-seconds 0.2 --out '" +
                                dir.file("j.mp4") + "'");
  EXPECT_EQ(video.exit_code, 0) << video.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("j.mp4")));

  // No plan: the route is still what the pose shows; nothing to compare it with.
  auto unplanned = test::run_magnav(analyze + "--out '" + dir.file("u") + "'");
  ASSERT_EQ(unplanned.exit_code, 0) << unplanned.err;
  const auto mu = nlohmann::json::parse(test::slurp(dir.file("u/metrics.json")));
  EXPECT_TRUE(mu["route"]["planned"].is_null());
  EXPECT_TRUE(mu["route"]["as_planned"].is_null());
  EXPECT_EQ(mu["route"]["taken"], nlohmann::json({"bypass", "spur"}));

  // A plan the run did not keep: reported, and the run still scored along what it drove.
  auto wrong = test::run_magnav(analyze + "--route spur --out '" + dir.file("w") + "'");
  ASSERT_EQ(wrong.exit_code, 0) << wrong.err;
  const auto mw = nlohmann::json::parse(test::slurp(dir.file("w/metrics.json")));
  EXPECT_EQ(mw["route"]["as_planned"], false);
  EXPECT_DOUBLE_EQ(mw["overall"]["rmse_mm"].get<double>(), m["overall"]["rmse_mm"].get<double>());

  // Odometry only: which branches it drove is unknown until the plan is given.
  TelemetryTable full = read_telemetry_csv(log);
  TelemetryTable odom;
  for (const char* c : {"t_s", "s_odom_mm", "e_est_mm"}) {
    odom.names.push_back(c);
    odom.columns.push_back(*full.column(c));
  }
  write_telemetry_csv(dir.file("odom.csv"), odom);
  const std::string odom_cmd = "analyze '" + dir.file("odom.csv") + "' --track '" + track + "' --route-end-tag 5 ";
  auto blind = test::run_magnav(odom_cmd + "--out '" + dir.file("b") + "'");
  EXPECT_EQ(blind.exit_code, 2);
  EXPECT_NE(blind.err.find(dir.file("odom.csv") + ": track 'junctions' has junctions and the log has no pose"),
            std::string::npos)
      << blind.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("b")));
  auto told = test::run_magnav(odom_cmd + "--route bypass,spur --out '" + dir.file("t") + "'");
  ASSERT_EQ(told.exit_code, 0) << told.err;
  const auto mt = nlohmann::json::parse(test::slurp(dir.file("t/metrics.json")));
  EXPECT_TRUE(mt["route"]["taken"].is_null());
  EXPECT_EQ(mt["route"]["planned"], nlohmann::json({"bypass", "spur"}));

  auto unknown = test::run_magnav(odom_cmd + "--route tunnel");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("branch 'tunnel', which the track does not have"), std::string::npos) << unknown.err;
  auto plain = test::run_magnav("analyze '" + log + "' --track '" + test::source_path("scenarios/tracks/paper.json") +
                                "' --route bypass");
  EXPECT_EQ(plain.exit_code, 2);
  EXPECT_NE(plain.err.find("--route and --route-end-tag are for tracks with junctions"), std::string::npos)
      << plain.err;
}

TEST(CliSimulate, BadScenarioExits2WithThePath) {
  test::TempDir dir;
  std::string bad = dir.write("bad.json", R"({"robot": {"plant": {"wheel_radius_m": 0}}, "track": ")" +
                                              test::source_path("scenarios/tracks/paper.json") + R"(", "seed": 1})");
  auto r = test::run_magnav("simulate '" + bad + "' --out '" + dir.file("o") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad + ": /robot/plant/wheel_radius_m: must be >= 0.005"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("o")));
  EXPECT_EQ(test::run_magnav("simulate /nonexistent.json").exit_code, 2);
  EXPECT_EQ(test::run_magnav("simulate '" + test::source_path("scenarios/paper-ir.json") + "' --seed x").exit_code, 2);
}

}  // namespace
}  // namespace magnav

namespace magnav {
namespace {

TEST(CliSweep, GridTimesSeedsSameResultsForAnyJobCountAndShards) {
  test::TempDir dir;
  std::string sweep = dir.write("s.json", R"({"scenario": ")" + test::source_path("scenarios/paper-ir.json") +
                                              R"(", "seeds": {"first": 1, "count": 3},
      "grid": {"environment.light_zone_lux": [500, 20000]}, "columns": ["status", "distance_mm"]})");
  auto one = test::run_magnav("sweep '" + sweep + "' --jobs 1 --out '" + dir.file("j1") + "'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  auto two = test::run_magnav("sweep '" + sweep + "' --jobs 2 --out '" + dir.file("j2") + "'");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const std::string rows = test::slurp(dir.file("j1/runs.csv"));
  EXPECT_EQ(rows, test::slurp(dir.file("j2/runs.csv")));
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 1 + 6);
  auto summary = nlohmann::json::parse(test::slurp(dir.file("j1/summary.json")));
  ASSERT_EQ(summary["points"].size(), 2u);
  // In the dark IR completes; under 20 klux it never does.
  EXPECT_DOUBLE_EQ(summary["points"][0]["completion_rate"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(summary["points"][1]["completion_rate"].get<double>(), 0.0);
  // Shards split the runs by index and together give the same rows.
  ASSERT_EQ(test::run_magnav("sweep '" + sweep + "' --shard 0/2 --out '" + dir.file("s0") + "'").exit_code, 0);
  ASSERT_EQ(test::run_magnav("sweep '" + sweep + "' --shard 1/2 --out '" + dir.file("s1") + "'").exit_code, 0);
  const std::string s0 = test::slurp(dir.file("s0/runs.csv")), s1 = test::slurp(dir.file("s1/runs.csv"));
  EXPECT_EQ(std::count(s0.begin(), s0.end(), '\n') + std::count(s1.begin(), s1.end(), '\n'), 2 + 6);
  EXPECT_NE(s0.find("\n0,1,"), std::string::npos);
  EXPECT_NE(s1.find("\n1,2,"), std::string::npos);
}

// sweep merge: the shards' folders give the one process's runs.csv, summary.json and
// shard.json byte for byte; shards that do not make one sweep are refused, naming why.
TEST(CliSweep, MergedShardsAreTheOneProcessSweepByteForByte) {
  test::TempDir dir;
  const std::string sc = test::source_path("scenarios/paper-ir.json");
  const std::string sweep = dir.write("s.json", R"({"scenario": ")" + sc + R"(", "seeds": {"first": 4, "count": 3},
      "grid": {"environment.light_zone_lux": [500, 20000]}, "columns": ["status", "distance_mm"]})");
  ASSERT_EQ(test::run_magnav("sweep '" + sweep + "' --out '" + dir.file("whole") + "'").exit_code, 0);
  for (int i = 0; i < 3; ++i) {
    const std::string shard = std::to_string(i) + "/3";
    ASSERT_EQ(test::run_magnav("sweep '" + sweep + "' --shard " + shard + " --out '" +
                               dir.file("s" + std::to_string(i)) + "'")
                  .exit_code,
              0);
  }
  const std::string s0 = dir.file("s0"), s1 = dir.file("s1"), s2 = dir.file("s2");
  // Given in any order.
  auto merged = test::run_magnav("sweep merge '" + s2 + "' '" + s0 + "' '" + s1 + "' --out '" + dir.file("m") + "'");
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  for (const char* f : {"runs.csv", "summary.json", "shard.json"}) {
    EXPECT_EQ(test::slurp(dir.file(std::string("m/") + f)), test::slurp(dir.file(std::string("whole/") + f))) << f;
  }
  const auto refused = [&](const std::string& args, const std::string& says) {
    auto r = test::run_magnav("sweep merge " + args + " --out '" + dir.file("bad") + "'");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad"))) << "nothing half-written";
  };
  refused("'" + s0 + "' '" + s1 + "'", "missing shard 2/3");
  refused("'" + s0 + "' '" + s1 + "' '" + s1 + "' '" + s2 + "'", "given twice");
  refused("'" + s0 + "' '" + dir.file("whole") + "'", "of a split into 1");
  refused("'" + dir.path().string() + "'", "no shard.json");
  // Another sweep's shard (other seeds): refused by its fingerprint.
  const std::string other = dir.write("o.json", R"({"scenario": ")" + sc + R"(", "seeds": {"first": 9, "count": 3},
      "grid": {"environment.light_zone_lux": [500, 20000]}, "columns": ["status", "distance_mm"]})");
  ASSERT_EQ(test::run_magnav("sweep '" + other + "' --shard 2/3 --out '" + dir.file("o2") + "'").exit_code, 0);
  refused("'" + s0 + "' '" + s1 + "' '" + dir.file("o2") + "'", "a shard of another sweep");
  // A shard that did not finish a run.
  std::filesystem::remove(dir.file("s1/runs/run-1.json"));
  refused("'" + s0 + "' '" + s1 + "' '" + s2 + "'", "run 1 of shard 1/3 is missing");
}

// A grid over an array field: its cells hold commas and are quoted, so every row keeps
// the header's column count.
// `magnav ARGS` run from the folder `cwd`, with paths as a user types them there.
test::CommandResult run_magnav_in(const std::string& cwd, const std::string& args) {
  return test::run_command("cd '" + cwd + "' && '" + std::string(MAGNAV_BINARY) + "' " + args);
}

// A user's own copy of the scenarios, named by relative paths: a run folder written from
// one folder reads the same from any other (its metrics.json names the scenario relative
// to itself), and a sweep merged from elsewhere is the one process's, byte for byte.
TEST(CliRunFolders, VideoAndSweepMergeReadTheSameFromAnyFolder) {
  test::TempDir dir;
  std::filesystem::copy(test::source_path("scenarios"), dir.file("scen"), std::filesystem::copy_options::recursive);
  std::filesystem::create_directories(dir.file("elsewhere/deeper"));
  const std::string root = dir.path().string(), elsewhere = dir.file("elsewhere/deeper");
  ASSERT_EQ(run_magnav_in(root, "simulate scen/paper-ir.json --seed 3 --out runs/ir").exit_code, 0);
  const auto m = nlohmann::json::parse(test::slurp(dir.file("runs/ir/metrics.json")));
  EXPECT_EQ(m["simulation"]["scenario"], "../../scen/paper-ir.json");
  const std::string video = "--size 160x96 --fps 10 --max-seconds 1 --msaa 1";
  const auto here = run_magnav_in(root, "video runs/ir --out here.mp4 " + video);
  ASSERT_EQ(here.exit_code, 0) << here.err;
  const auto there = run_magnav_in(elsewhere, "video ../../runs/ir --out there.mp4 " + video);
  ASSERT_EQ(there.exit_code, 0) << there.err;
  EXPECT_EQ(test::slurp(dir.file("here.mp4")), test::slurp(dir.file("elsewhere/deeper/there.mp4")));
  // A folder whose scenario has moved is refused, naming the folder's record and where it points.
  std::filesystem::rename(dir.file("scen/paper-ir.json"), dir.file("scen/moved.json"));
  const auto moved = run_magnav_in(elsewhere, "video ../../runs/ir --out gone.mp4 " + video);
  EXPECT_EQ(moved.exit_code, 2);
  EXPECT_NE(moved.err.find("runs/ir/metrics.json: /simulation/scenario: ../../scen/paper-ir.json"), std::string::npos)
      << moved.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("elsewhere/deeper/gone.mp4")));
  std::filesystem::rename(dir.file("scen/moved.json"), dir.file("scen/paper-ir.json"));

  dir.write("scen/s.json", R"({"scenario": "paper-ir.json", "seeds": {"first": 4, "count": 2},
      "grid": {"environment.light_zone_lux": [500, 20000]}, "columns": ["status", "distance_mm"]})");
  ASSERT_EQ(run_magnav_in(root, "sweep scen/s.json --out whole").exit_code, 0);
  for (int i = 0; i < 2; ++i) {
    const std::string k = std::to_string(i);
    ASSERT_EQ(run_magnav_in(root, "sweep scen/s.json --shard " + k + "/2 --out s" + k).exit_code, 0);
  }
  const auto merged = run_magnav_in(elsewhere, "sweep merge ../../s1 ../../s0 --out ../../m");
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  for (const char* f : {"runs.csv", "summary.json", "shard.json"}) {
    EXPECT_EQ(test::slurp(dir.file(std::string("m/") + f)), test::slurp(dir.file(std::string("whole/") + f))) << f;
  }
}

// magnav report of a folder simulate wrote draws the run's figures from its log, through
// the same analysis as analyze --figures: each one the very drawing analyze makes of that
// log, from any working folder.
TEST(CliRunFolders, AReportOfASimulatedRunDrawsItsFigures) {
  test::TempDir dir;
  std::filesystem::copy(test::source_path("scenarios"), dir.file("scen"), std::filesystem::copy_options::recursive);
  std::filesystem::create_directories(dir.file("elsewhere"));
  const std::string root = dir.path().string();
  ASSERT_EQ(run_magnav_in(root, "simulate scen/paper-ir.json --out run").exit_code, 0);
  const auto page = run_magnav_in(dir.file("elsewhere"), "report ../run --out page.html");
  ASSERT_EQ(page.exit_code, 0) << page.err;
  ASSERT_EQ(
      run_magnav_in(root, "analyze run/telemetry.csv --track scen/tracks/paper.json --name paper-ir --figures --out an")
          .exit_code,
      0);
  const std::string html = test::slurp(dir.file("elsewhere/page.html"));
  for (const char* figure : {"error-vs-distance", "overlay", "pitch"}) {
    const std::string svg = test::slurp(dir.file(std::string("an/") + figure + ".svg"));
    const std::size_t open = svg.find('>', svg.find("<svg")) + 1;
    const std::string drawing = svg.substr(open, svg.rfind("</svg>") - open);
    EXPECT_NE(html.find(drawing), std::string::npos) << figure << " is not analyze's drawing of the run";
  }
  EXPECT_EQ(html.find("analyse the log with --figures"), std::string::npos);
}

TEST(CliSweep, ArrayGridValuesAreQuotedInRunsCsv) {
  test::TempDir dir;
  std::string sweep = dir.write("s.json", R"({"scenario": ")" + test::source_path("scenarios/paper-ir.json") +
                                              R"(", "seeds": {"first": 1, "count": 1},
      "grid": {"robot.geometry.ir_positions_mm": [[6, -6], [5.5, -5.5]]}, "columns": ["status"]})");
  auto r = test::run_magnav("sweep '" + sweep + "' --out '" + dir.file("o") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string rows = test::slurp(dir.file("o/runs.csv"));
  EXPECT_NE(rows.find(",\"[6,-6]\","), std::string::npos) << rows;
  EXPECT_NE(rows.find(",\"[5.5,-5.5]\","), std::string::npos) << rows;
}

TEST(CliSweep, BadSweepsExit2) {
  test::TempDir dir;
  std::string sc = test::source_path("scenarios/paper-ir.json");
  std::string typo = dir.write("t.json", R"({"scenario": ")" + sc + R"(", "seeds": {"first": 1, "count": 1},
      "grid": {"robot.firmware.steering.kpp": [1]}})");
  auto r = test::run_magnav("sweep '" + typo + "' --out '" + dir.file("o") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(typo + ": /grid/robot.firmware.steering.kpp/0:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key"), std::string::npos) << r.err;
  std::string ok = dir.write("ok.json", R"({"scenario": ")" + sc + R"(", "seeds": {"first": 1, "count": 1}})");
  EXPECT_EQ(test::run_magnav("sweep '" + ok + "' --shard 2/2").exit_code, 2);
  EXPECT_EQ(test::run_magnav("sweep '" + ok + "' --shard x").exit_code, 2);
  EXPECT_EQ(test::run_magnav("sweep '" + ok + "' --jobs 0").exit_code, 2);
  std::string noseeds = dir.write("n.json", R"({"scenario": ")" + sc + R"("})");
  EXPECT_EQ(test::run_magnav("sweep '" + noseeds + "'").exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("o")));
}

}  // namespace
}  // namespace magnav

namespace magnav {
namespace {

TEST(CliFigures, WritesEveryFigureAsPngAndSvg) {
  test::TempDir dir;
  auto r = test::run_magnav("figures --scenarios '" + test::source_path("scenarios") + "' --out '" + dir.file("out") +
                            "' --no-videos");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"fig1", "fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "trajectories",
                        "table1", "junction-route"}) {
    for (const char* ext : {".png", ".svg"}) {
      const std::string path = dir.file("out/figures/") + f + ext;
      ASSERT_TRUE(std::filesystem::exists(path)) << path;
      EXPECT_GT(std::filesystem::file_size(path), 2000u) << path;
    }
  }
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/table1/table1.tex")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/runs/paper-ir/telemetry.csv")));
  // The junction run: routed as planned, the figure naming its junctions.
  const auto jm = nlohmann::json::parse(test::slurp(dir.file("out/runs/junction-route/metrics.json")));
  EXPECT_EQ(jm["route"]["as_planned"], true);
  EXPECT_NE(test::slurp(dir.file("out/figures/junction-route.svg")).find(">merge bypass<"), std::string::npos);
  EXPECT_NE(r.out.find("Aborted at"), std::string::npos);
  EXPECT_EQ(test::run_magnav("figures --scenarios /nonexistent --no-videos").exit_code, 2);
  // No GL provider at all: a clear message, not a crash.
  auto nogl = test::run_magnav(
      "figures --scenarios '" + test::source_path("scenarios") + "' --out '" + dir.file("x") + "' --no-videos",
      "MAGNAV_GL_PROVIDER=none");
  EXPECT_EQ(nogl.exit_code, 2);
  EXPECT_NE(nogl.err.find("no off-screen OpenGL"), std::string::npos) << nogl.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x"))) << "nothing is written when rendering cannot start";
  EXPECT_EQ(test::run_magnav("video /nonexistent --out x.mp4").exit_code, 2);
  EXPECT_EQ(test::run_magnav("video '" + dir.file("out/runs/paper-ir") + "' --out x.mp4 --size 13x7").exit_code, 2);
  EXPECT_EQ(test::run_magnav("video '" + dir.file("out/runs/paper-ir") + "' --out x.mp4 --msaa 3").exit_code, 2);
}

}  // namespace
}  // namespace magnav

namespace magnav {
namespace {

// SIGTERM in the middle of a sweep keeps only complete files; a rerun resumes from them
// and ends with the same rows as a sweep that was never interrupted.
TEST(CliSweep, SigtermKeepsCompleteRunsAndARerunResumes) {
  test::TempDir dir;
  std::string sweep =
      dir.write("s.json", R"({"scenario": ")" + test::source_path("scenarios/paper-magnetic.json") +
                              R"(", "seeds": {"first": 1, "count": 40}, "columns": ["status", "overall.rmse_mm"]})");
  ASSERT_EQ(test::run_magnav("sweep '" + sweep + "' --jobs 2 --out '" + dir.file("whole") + "'").exit_code, 0);

  const pid_t pid = test::spawn_magnav({"sweep", sweep, "--jobs", "1", "--out", dir.file("cut")}, dir.file("err"));
  // Wait until some runs are on disk, then stop it.
  for (int i = 0; i < 400; ++i) {
    std::error_code ec;
    if (std::filesystem::exists(dir.file("cut/runs/run-5.json"), ec)) break;
    ::usleep(10000);
  }
  ::kill(pid, SIGTERM);
  EXPECT_EQ(test::wait_exit_code(pid), 143) << test::slurp(dir.file("err"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("cut/runs.csv")));
  int kept = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.file("cut/runs"))) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << "temporary file left behind: " << name;
    nlohmann::json j;
    EXPECT_NO_THROW(j = nlohmann::json::parse(test::slurp(e.path().string()))) << name;
    ++kept;
  }
  ASSERT_GT(kept, 0);
  ASSERT_LT(kept, 40) << "the sweep finished before it could be stopped";

  auto resumed = test::run_magnav("sweep '" + sweep + "' --jobs 2 --out '" + dir.file("cut") + "'");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resumed " + std::to_string(kept) + " runs"), std::string::npos) << resumed.err;
  EXPECT_EQ(test::slurp(dir.file("cut/runs.csv")), test::slurp(dir.file("whole/runs.csv")));
}

}  // namespace
}  // namespace magnav

namespace magnav {
namespace {

TEST(CliStudies, LightSpeedAndSchedulingStudies) {
  test::TempDir dir;
  auto r = test::run_magnav("studies --scenarios '" + test::source_path("scenarios") + "' --seeds 2 --out '" +
                            dir.file("s") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"lux/lux.png", "lux/lux.svg", "lux/summary.md"})
    EXPECT_TRUE(std::filesystem::exists(dir.file("s/") + f)) << f;
  const std::string md = test::slurp(dir.file("s/lux/summary.md"));
  EXPECT_NE(md.find("| 100 | 100 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 100000 | 0 % |"), std::string::npos) << md;
  // The crossing comes from the IR model's saturation, between 4 and 12 klux.
  const auto at = md.find("falls below 50 % at about ");
  ASSERT_NE(at, std::string::npos) << md;
  const double lux = std::stod(md.substr(at + 26));
  EXPECT_GT(lux, 4000);
  EXPECT_LT(lux, 12000);
  EXPECT_NE(md.find("Magnetic completion stays above 50 % everywhere"), std::string::npos) << md;
  // Speed (lights off): IR loses corners above the paper's speed (at 400 mm/s about nine
  // runs in ten: with two seeds, at most one completes); magnetic does not.
  const std::string speed = test::slurp(dir.file("s/speed/summary.md"));
  const auto row = [&](int mm_s) {
    const auto pos = speed.find("\n| " + std::to_string(mm_s) + " | ");
    EXPECT_NE(pos, std::string::npos) << speed;
    std::vector<double> cells;
    std::string line = speed.substr(pos + 1, speed.find('\n', pos + 1) - pos - 1);
    for (std::size_t p = line.find('|'); p != std::string::npos && p + 1 < line.size(); p = line.find('|', p + 1)) {
      cells.push_back(std::atof(line.c_str() + p + 1));
    }
    return cells;  // mm/s, IR completion %, IR turn max, IR pitch, magnetic completion %, turn max, pitch
  };
  const std::vector<double> paper_speed = row(140), fast = row(400);
  ASSERT_GE(fast.size(), 7u);
  ASSERT_GE(paper_speed.size(), 7u);
  EXPECT_LE(fast[1], 50.0) << speed;
  EXPECT_GT(fast[2], paper_speed[2]) << "IR's corner error grows with speed";
  EXPECT_GT(fast[2], fast[5]) << "IR cuts the corners more than the magnetic array";
  EXPECT_NE(speed.find("magnetic completes in at least half the runs up to 400 mm/s"), std::string::npos) << speed;
  // Scheduling: on one core the balance jitter is the navigation time; on two it is not.
  const std::string sched = test::slurp(dir.file("s/scheduling/summary.md"));
  EXPECT_NE(sched.find("| 8000 | 14.00 |"), std::string::npos) << sched;
  EXPECT_NE(sched.find("| 8014.00 |"), std::string::npos) << sched;
  for (const char* f : {"speed/speed.png", "scheduling/scheduling.svg", "air-gap/air-gap.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file("s/") + f)) << f;
  }
  // Air gap: the calibrated estimator holds the paper's 5 mm and more; the printed formula,
  // compressed ~30x by the sensors' null, never steers hard enough for the corners.
  const std::string gap = test::slurp(dir.file("s/air-gap/summary.md"));
  EXPECT_NE(gap.find("| 5 | 100 % |"), std::string::npos) << gap;
  EXPECT_NE(gap.find("15 mm, raw formula: fails even at 2 mm."), std::string::npos) << gap;
  EXPECT_EQ(test::run_magnav("studies --seeds 0").exit_code, 2);
  // Tuning: both searches beat the paper gains on their training seeds; the figure exists.
  const std::string tune = test::slurp(dir.file("s/tune/summary.md"));
  EXPECT_NE(tune.find("## fixed gains"), std::string::npos) << tune;
  EXPECT_NE(tune.find("## error-scheduled kp"), std::string::npos) << tune;
  for (const char* variant : {"fixed", "scheduled"}) {
    const auto j = nlohmann::json::parse(test::slurp(dir.file("s/tune/") + variant + "/tune.json"));
    EXPECT_LT(j["checks"][0]["tuned"]["objective"].get<double>(), j["checks"][0]["start"]["objective"].get<double>())
        << variant;
  }
  EXPECT_TRUE(std::filesystem::exists(dir.file("s/tune/tune.svg")));
  // Adaptive steering, on held-out cases: the speed schedule lowers the error where the speed
  // steps up (the curve's steady error goes as v / kp) and changes little at a constant speed.
  const std::string adaptive = test::slurp(dir.file("s/adaptive/summary.md"));
  const auto cells = [&](const std::string& head) {
    const auto pos = adaptive.find("\n| " + head + " |");
    EXPECT_NE(pos, std::string::npos) << adaptive;
    std::vector<double> out;
    if (pos == std::string::npos) return out;
    const std::string line = adaptive.substr(pos + 1, adaptive.find('\n', pos + 1) - pos - 1);
    for (std::size_t p = line.find('|', 1); p != std::string::npos && p + 1 < line.size(); p = line.find('|', p + 1)) {
      out.push_back(std::atof(line.c_str() + p + 1));
    }
    return out;  // paper RMSE, completion, tuned RMSE, completion, scheduled RMSE, completion, tuned+scheduled,
                 // completion
  };
  const std::vector<double> step = cells("1. speed step to 250 mm/s"), heavy = cells("2. heavier robot");
  ASSERT_GE(step.size(), 8u);
  ASSERT_GE(heavy.size(), 8u);
  EXPECT_LT(step[4], step[0]) << adaptive;
  EXPECT_NEAR(heavy[4] / heavy[0], 1.0, 0.1) << adaptive;
  for (const char* c : {"3. figure-eight", "4. junction route"}) EXPECT_GE(cells(c).size(), 8u) << c;
  for (const char* f : {"adaptive/adaptive.png", "adaptive-gains/adaptive-gains.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file("s/") + f)) << f;
  }
  EXPECT_NE(test::slurp(dir.file("s/adaptive-gains/summary.md")).find("- speed-scheduled kp: kp "), std::string::npos);
}

// A small tuning run: the search stays in its box, improves on its start on the training
// seeds, writes a mergeable patch and gives the same bytes twice.
TEST(CliTune, ImprovesWithinBoundsDeterministically) {
  test::TempDir dir;
  const std::string base = "tune '" + test::source_path("scenarios/paper-magnetic.json") +
                           "' --param robot.firmware.steering.kp_mm_s_per_mm=8:30"
                           " --param robot.firmware.steering.kd_mm_s_per_mm_per_s=0.5:3 --objective rmse"
                           " --seeds 2 --held-out 1 --second-track none --evaluations 10 --out ";
  auto r = test::run_magnav(base + "'" + dir.file("a") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(test::run_magnav(base + "'" + dir.file("b") + "'").exit_code, 0);
  EXPECT_EQ(test::slurp(dir.file("a/tune.json")), test::slurp(dir.file("b/tune.json")));
  const auto j = nlohmann::json::parse(test::slurp(dir.file("a/tune.json")));
  EXPECT_LE(j["search"]["evaluations"].get<int>(), 10);
  EXPECT_EQ(j["params"][0]["start"].get<double>(), test::robot_file_kp());  // the robot file's gain
  const double lo[] = {8, 0.5}, hi[] = {30, 3};
  for (const auto& e : j["history"]) {
    for (int i = 0; i < 2; ++i) {
      EXPECT_GE(e["x"][i].get<double>(), lo[i]);
      EXPECT_LE(e["x"][i].get<double>(), hi[i]);
    }
  }
  ASSERT_EQ(j["checks"].size(), 2u);  // training, held-out; no second track
  EXPECT_LT(j["checks"][0]["tuned"]["objective"].get<double>(), j["checks"][0]["start"]["objective"].get<double>());
  const auto patch = nlohmann::json::parse(test::slurp(dir.file("a/tuned-patch.json")));
  EXPECT_EQ(patch["overrides"]["firmware"]["steering"]["kp_mm_s_per_mm"], j["params"][0]["tuned"]);
  // Bad input: exit 2, one line, nothing written.
  const std::string sc = " '" + test::source_path("scenarios/paper-magnetic.json") + "'";
  for (const std::string& bad :
       {std::string("tune") + sc + " --param robot.firmware.steering.kp_mm_s_per_mm",
        std::string("tune") + sc + " --param robot.firmware.steering.kp_mm_s_per_mm=9:3",
        std::string("tune") + sc + " --param robot.firmware.steering.kp_mm_s_per_mm=1:x",
        std::string("tune") + sc + " --param robot.firmware.steering.kp_mm_s_per_mm=1:9 --objective speed",
        std::string("tune") + sc + " --param robot.firmware.steering.no_such_gain=1:9",
        std::string("tune") + sc + " --param robot.name=1:9",
        std::string("tune") + sc +
            " --param robot.firmware.steering.kp_mm_s_per_mm=1:9 --set robot.firmware.steering.schedule=sometimes"}) {
    const auto b = test::run_magnav(bad + " --evaluations 3 --seeds 1 --held-out 0 --out '" + dir.file("bad") + "'");
    EXPECT_EQ(b.exit_code, 2) << bad << "\n" << b.err;
    EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1) << b.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad")));
}

}  // namespace
}  // namespace magnav
