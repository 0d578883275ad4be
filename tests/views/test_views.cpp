// Figures and videos of logged runs: what analyze --figures writes for a log on the paper
// track and on a loop, the comparison of two logs, a video of a log, and the refusals.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/track_file.hpp"
#include "tests/support/synthetic_log.hpp"
#include "tests/support/test_support.hpp"
#include "tests/support/video_frames.hpp"
#include "views/jobs.hpp"

namespace magnav::views {
namespace {

// xmllint parses the file: 0 when it is well-formed XML.
int xml_errors(const std::string& file) { return std::system(("xmllint --noout '" + file + "' 2>/dev/null").c_str()); }

class Views : public ::testing::Test {
 protected:
  test::TempDir dir;
  std::string paper = test::source_path("scenarios/tracks/paper.json");
  // A posed log on the paper track, wobbling, with pitch and the robot's own estimate.
  std::string posed_log(const std::string& name, double amplitude) {
    const Track t = load_track_file(paper);
    test::SyntheticLog spec;
    spec.pose = true;
    spec.estimate = true;
    spec.e_true = [amplitude](double s, double) { return amplitude * std::sin(s / 80); };
    spec.e_est = [amplitude](double s, double) { return amplitude * std::sin(s / 80 + 0.2); };
    spec.pitch_deg = [](double time) { return 0.5 * std::sin(3 * time); };
    const std::string file = dir.file(name + ".csv");
    write_telemetry_csv(file, make_log(t, spec));
    return file;
  }
  AnalyzeJob job(std::vector<std::string> logs, const std::string& track, const std::string& out) {
    AnalyzeJob j;
    j.logs = std::move(logs);
    j.track = track;
    j.out = dir.file(out);
    return j;
  }
};

TEST_F(Views, EveryFigureOfALogOnThePaperTrack) {
  FigureRequest all;
  all.all = true;
  run_analyze_with_figures(job({posed_log("robot", 3)}, paper, "one"), all, nullptr);
  for (const char* f : {"error-vs-distance", "overlay", "pitch"}) {
    const std::string png = dir.file(std::string("one/") + f + ".png"),
                      svg = dir.file(std::string("one/") + f + ".svg");
    const cv::Mat img = cv::imread(png);
    ASSERT_FALSE(img.empty()) << png;
    EXPECT_GE(img.cols, 1050) << "print size";
    EXPECT_EQ(xml_errors(svg), 0) << svg;
  }
  EXPECT_EQ(cv::imread(dir.file("one/error-vs-distance.png")).cols, 2150) << "a double column";
  // Every region of the track is named, in the error plot and on the overlay.
  const std::string evd = test::slurp(dir.file("one/error-vs-distance.svg")),
                    ov = test::slurp(dir.file("one/overlay.svg"));
  for (const TrackRegion& r : load_track_file(paper).regions) {
    EXPECT_NE(evd.find(">" + r.name + "<"), std::string::npos) << r.name;
    EXPECT_NE(ov.find(">" + r.name + "<"), std::string::npos) << r.name;
  }
  EXPECT_NE(evd.find("estimated error"), std::string::npos) << "both channels";
  EXPECT_NE(ov.find("|lateral error| (mm)"), std::string::npos) << "the colour bar";
}

TEST_F(Views, TwoLogsGetAComparisonOfEachKindNamingBoth) {
  FigureRequest all;
  all.all = true;
  AnalyzeJob j = job({posed_log("calm", 1), posed_log("rough", 4)}, paper, "two");
  j.names = {"calm robot", "rough robot"};
  run_analyze_with_figures(j, all, nullptr);
  for (const char* f : {"error-vs-distance", "overlay", "pitch"}) {
    const std::string svg = test::slurp(dir.file(std::string("two/comparison-") + f + ".svg"));
    EXPECT_NE(svg.find("calm robot"), std::string::npos) << f;
    EXPECT_NE(svg.find("rough robot"), std::string::npos) << f;
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("two/calm-robot/") + f + ".png"))) << f;
  }
}

TEST_F(Views, ALoopsLapsAreOverlaid) {
  // A 2000 mm loop: four straights and four quarter arcs of radius 100 mm.
  const std::string loop = dir.write("loop.json", R"({"name": "loop", "closed": true, "start": {"x_mm": 0, "y_mm": 0},
    "pieces": [{"kind": "straight", "length_mm": 342.92}, {"kind": "arc", "direction": "left", "angle_deg": 90, "radius_mm": 100},
               {"kind": "straight", "length_mm": 342.92}, {"kind": "arc", "direction": "left", "angle_deg": 90, "radius_mm": 100},
               {"kind": "straight", "length_mm": 342.92}, {"kind": "arc", "direction": "left", "angle_deg": 90, "radius_mm": 100},
               {"kind": "straight", "length_mm": 342.92}, {"kind": "arc", "direction": "left", "angle_deg": 90, "radius_mm": 100}],
    "regions": [{"name": "back straight", "kind": "straight", "s_start_mm": 550, "s_end_mm": 850}]})");
  const Track t = load_track_file(loop);
  TelemetryTable log;
  for (const char* c : {"t_s", "x_mm", "y_mm"}) log.add_column(c);
  for (int i = 0; i * 0.01 < 2.5 * t.length_mm / 200; ++i) {
    const double s = 200 * i * 0.01;
    const Pose2 p = track_pose_at(t, std::fmod(s, t.length_mm));
    const Vec2 q = p.position + 2 * std::sin(s / 50) * left_normal(p.heading_rad);
    log.columns[0].push_back(i * 0.01), log.columns[1].push_back(q.x_mm), log.columns[2].push_back(q.y_mm);
  }
  write_telemetry_csv(dir.file("laps.csv"), log);
  FigureRequest all;
  all.all = true;
  const AnalyzeResult r = run_analyze_with_figures(job({dir.file("laps.csv")}, loop, "loop"), all, nullptr);
  ASSERT_EQ(r.runs[0].primary.laps.size(), 3u);
  const std::string evd = test::slurp(dir.file("loop/error-vs-distance.svg"));
  for (const char* lap : {"lap 0", "lap 1", "lap 2"}) EXPECT_NE(evd.find(lap), std::string::npos) << lap;
  EXPECT_NE(evd.find("back straight"), std::string::npos);
  EXPECT_EQ(xml_errors(dir.file("loop/overlay.svg")), 0);
  EXPECT_FALSE(std::filesystem::exists(dir.file("loop/pitch.png"))) << "no pitch logged: no pitch figure";
}

TEST_F(Views, AFigureALogCannotHaveIsRefusedBeforeAnythingIsWritten) {
  // Odometry and an estimate, no pose: no overlay.
  const Track t = load_track_file(paper);
  test::SyntheticLog odo;
  odo.truth = false;
  odo.estimate = true;
  odo.e_est = [](double s, double) { return std::sin(s / 90); };
  write_telemetry_csv(dir.file("odo.csv"), make_log(t, odo));
  FigureRequest overlay;
  overlay.names = {"overlay"};
  try {
    run_analyze_with_figures(job({dir.file("odo.csv")}, paper, "no"), overlay, nullptr);
    FAIL() << "an overlay of a log without a pose was drawn";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("odo.csv") + ": an overlay needs a pose (x_mm, y_mm or sx_mm, sy_mm)");
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("no")));
  // With --figures the same log gets the figures it can have, and a note on the others.
  FigureRequest all;
  all.all = true;
  std::string notes;
  run_analyze_with_figures(job({dir.file("odo.csv")}, paper, "some"), all,
                           [&](const std::string& l) { notes += l + "\n"; });
  EXPECT_TRUE(std::filesystem::exists(dir.file("some/error-vs-distance.svg")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("some/overlay.svg")));
  EXPECT_NE(notes.find("no overlay figure: an overlay needs a pose"), std::string::npos) << notes;
  FigureRequest typo;
  typo.names = {"overlays"};
  EXPECT_THROW(run_analyze_with_figures(job({dir.file("odo.csv")}, paper, "typo"), typo, nullptr), InputError);
}

TEST_F(Views, AVideoOfALogHasTheFramesAndSizeAskedFor) {
  LogVideoJob v;
  v.log = posed_log("robot", 2);
  v.track = paper;
  v.out = dir.file("robot.mp4");
  v.video.width = 320, v.video.height = 240, v.video.fps = 10, v.video.max_seconds = 2.0, v.msaa = 1;
  run_log_video_job(v, nullptr);
  const int n = test::count_video_frames(v.out, 320, 240);
  EXPECT_EQ(n, 21);
  // A log with no pose cannot be replayed: said so, no file.
  const Track t = load_track_file(paper);
  test::SyntheticLog odo;
  write_telemetry_csv(dir.file("odo.csv"), make_log(t, [] {
                        test::SyntheticLog s;
                        s.e_true = [](double x, double) { return std::sin(x / 90); };
                        return s;
                      }()));
  v.log = dir.file("odo.csv");
  v.out = dir.file("odo.mp4");
  try {
    run_log_video_job(v, nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a video needs a pose"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("odo.mp4")));
}

}  // namespace
}  // namespace magnav::views
