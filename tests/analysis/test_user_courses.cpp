// A user's own course, as competition line followers give theirs: a CSV of the target
// points the robot steers through (tests/fixtures/competition-course.csv, every 15 mm, no
// regions declared), and a pose log sampled by distance with no clock. The course is
// segmented from its curvature into the kinds the test laid it out with, and every
// segment's figures agree with an independent projection written here: the nearest point
// of the fixture's own polyline, found by brute force over all its segments.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/analyze.hpp"
#include "analysis/metrics_json.hpp"
#include "analysis/report.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/track_crossings.hpp"
#include "core/track_file.hpp"
#include "core/track_json.hpp"
#include "tests/support/analysis_calls.hpp"
#include "tests/support/course_geometry.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

using test::Course;
using test::CoursePiece;

constexpr double kDeg = kPi / 180;

// The fixture's layout (tests/fixtures/make_competition_course.py), piece by piece.
Course competition_course() {
  Course c;
  const auto straight = [&](double l) { c.pieces.push_back({CoursePiece::straight, l, 0}); };
  const auto arc = [&](double deg, double r) {
    c.pieces.push_back({CoursePiece::arc, std::abs(deg) * kDeg * r, deg * kDeg});
  };
  const auto corner = [&](double deg) { c.pieces.push_back({CoursePiece::vertex, 0, deg * kDeg}); };
  straight(400), corner(90), straight(300), arc(-60, 250), arc(60, 250), straight(300), arc(180, 150), straight(400),
      corner(-90), straight(300), arc(90, 500), straight(300);
  return c;
}

struct Point {
  double x, y;
};

std::vector<Point> fixture_points() {
  std::ifstream f(test::source_path("tests/fixtures/competition-course.csv"));
  std::string line;
  std::getline(f, line);  // x_mm,y_mm
  std::vector<Point> pts;
  while (std::getline(f, line)) {
    Point p;
    if (std::sscanf(line.c_str(), "%lf,%lf", &p.x, &p.y) == 2) pts.push_back(p);
  }
  return pts;
}

// The independent projection: the nearest point over every segment of the polyline.
struct Foot {
  double s, e;  // arc length along the polyline, signed offset (left positive)
};
Foot nearest_on(const std::vector<Point>& pts, double x, double y) {
  Foot best{0, 0};
  double best_d = INFINITY, s0 = 0;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const double dx = pts[k + 1].x - pts[k].x, dy = pts[k + 1].y - pts[k].y, len = std::hypot(dx, dy);
    const double u = std::clamp(((x - pts[k].x) * dx + (y - pts[k].y) * dy) / (len * len), 0.0, 1.0);
    const double fx = pts[k].x + u * dx, fy = pts[k].y + u * dy, d = std::hypot(x - fx, y - fy);
    if (d < best_d) {
      best_d = d;
      const double side = dx * (y - fy) - dy * (x - fx);
      best = {s0 + u * len, side >= 0 ? d : -d};
    }
    s0 += len;
  }
  return best;
}

// A pose every 15 mm of travel along the course's own geometry, offset by a smooth e(s)
// within 4 mm; no clock.
TelemetryTable distance_log(const Course& c, double step = 15) {
  TelemetryTable log;
  log.add_column("x_mm"), log.add_column("y_mm");
  for (double s = 0; s <= c.length(); s += step) {
    double x, y;
    c.point_beside(s, 3 * std::sin(s / 170) + std::sin(s / 23), x, y);
    log.columns[0].push_back(x), log.columns[1].push_back(y);
  }
  return log;
}

TEST(UserCourses, ACompetitionCourseOfPointsIsSegmentedIntoTheKindsItWasLaidOutWith) {
  const Track track = load_track_file(test::source_path("tests/fixtures/competition-course.csv"));
  EXPECT_EQ(track.regions_from, RegionSource::curvature);
  ASSERT_TRUE(track.segment_rule.has_value());
  struct Expect {
    RegionKind kind;
    double turn_deg, radius_mm;  // radius 0: none
  };
  const std::vector<Expect> want = {
      {RegionKind::straight, 0, 0},  {RegionKind::corner, 90, 0},  {RegionKind::straight, 0, 0},
      {RegionKind::curve, -60, 250}, {RegionKind::curve, 60, 250}, {RegionKind::straight, 0, 0},
      {RegionKind::curve, 180, 150}, {RegionKind::straight, 0, 0}, {RegionKind::corner, -90, 0},
      {RegionKind::straight, 0, 0},  {RegionKind::curve, 90, 500}, {RegionKind::straight, 0, 0}};
  ASSERT_EQ(track.regions.size(), want.size()) << track_info_json(track).dump(1);
  double s = 0;
  for (std::size_t k = 0; k < want.size(); ++k) {
    const TrackRegion& r = track.regions[k];
    EXPECT_EQ(r.kind, want[k].kind) << r.name;
    EXPECT_NEAR(r.s_start_mm, s, 1e-9) << r.name << ": the segments tile the course";
    s = r.s_end_mm;
    if (want[k].kind == RegionKind::straight) continue;
    ASSERT_TRUE(r.shape.turn_deg.has_value()) << r.name;
    // The polyline's chords turn a half step less at an S-bend's inflection point.
    EXPECT_NEAR(*r.shape.turn_deg, want[k].turn_deg, 2.5) << r.name;
    if (want[k].radius_mm > 0) {
      ASSERT_TRUE(r.shape.radius_mm.has_value()) << r.name;
      EXPECT_NEAR(*r.shape.radius_mm, want[k].radius_mm, 0.05 * want[k].radius_mm) << r.name;
    }
  }
  EXPECT_NEAR(s, track.length_mm, 1e-9);
  // The corners' windows: 50 mm before the vertex to 150 mm after (400 mm in, and 2394.6).
  EXPECT_NEAR(track.regions[1].s_start_mm, 350, 0.5);
  EXPECT_NEAR(track.regions[1].s_end_mm, 550, 0.5);
  // The hairpin from its first point to its last (1523.5 to 1994.6 mm along the chords).
  EXPECT_NEAR(track.regions[6].s_start_mm, 1523.5, 1.0);
  EXPECT_NEAR(track.regions[6].s_end_mm, 1994.6, 1.0);
}

// Each segment's max |e| and RMSE (weighted by the distance travelled, the log having no
// clock) as the independent projection gives them, with the segments' own s ranges.
TEST(UserCourses, EachSegmentsFiguresAgreeWithAnIndependentProjection) {
  const std::string csv = test::source_path("tests/fixtures/competition-course.csv");
  const Track track = load_track_file(csv);
  const std::vector<Point> pts = fixture_points();
  const TelemetryTable log = distance_log(competition_course());
  const RunMetrics m = test::analyze_table(log, track, {}, "course-run.csv");
  EXPECT_EQ(m.weighting, Weighting::distance);
  EXPECT_EQ(m.status, RunStatus::completed) << m.status_reason;
  EXPECT_FALSE(m.duration_s.has_value());
  EXPECT_EQ(m.projection.off_perpendicular, 0u);
  std::vector<Foot> feet;
  for (std::size_t i = 0; i < log.rows(); ++i) feet.push_back(nearest_on(pts, log.columns[0][i], log.columns[1][i]));
  ASSERT_EQ(m.primary.segments.size(), track.regions.size());
  for (const SegmentMetrics& seg : m.primary.segments) {
    // The samples in [start, end) (the course's end in its last), and the intervals between
    // two of them that follow one another, each weighted by how far the robot went along.
    double max_abs = 0, int_sq = 0, travel = 0;
    std::size_t n = 0;
    bool prev_in = false;
    for (std::size_t i = 0; i < feet.size(); ++i) {
      const bool in = feet[i].s >= seg.s_start_mm &&
                      (feet[i].s < seg.s_end_mm || (seg.s_end_mm >= track.length_mm && feet[i].s <= seg.s_end_mm));
      if (in) {
        ++n, max_abs = std::max(max_abs, std::abs(feet[i].e));
        if (prev_in) {
          const double ds = std::abs(feet[i].s - feet[i - 1].s);
          int_sq += 0.5 * (feet[i].e * feet[i].e + feet[i - 1].e * feet[i - 1].e) * ds, travel += ds;
        }
      }
      prev_in = in;
    }
    ASSERT_GT(n, 3u) << seg.name;
    EXPECT_EQ(seg.stats.samples, n) << seg.name;
    EXPECT_NEAR(*seg.stats.max_abs_mm, max_abs, 1e-6) << seg.name;
    EXPECT_NEAR(*seg.stats.rmse_mm, std::sqrt(int_sq / travel), 1e-6) << seg.name;
    EXPECT_NEAR(seg.stats.span, travel, 1e-6) << seg.name << ": the distance travelled in it";
  }
}

// At a constant speed, weighting by distance is weighting by time: the same pose log with
// and without its clock gives the same weighted figures.
TEST(UserCourses, AtAConstantSpeedDistanceWeightingIsTimeWeighting) {
  const Track track = load_track_file(test::source_path("tests/fixtures/competition-course.csv"));
  TelemetryTable untimed = distance_log(competition_course(), 7.5);
  TelemetryTable timed = untimed;
  const int t = timed.add_column("t_s");
  for (std::size_t i = 0; i < timed.rows(); ++i)
    timed.columns[static_cast<std::size_t>(t)][i] = 7.5 * static_cast<double>(i) / 150.0;
  const RunMetrics a = test::analyze_table(untimed, track, {}, "untimed.csv");
  const RunMetrics b = test::analyze_table(timed, track, {}, "timed.csv");
  EXPECT_EQ(a.weighting, Weighting::distance);
  EXPECT_EQ(b.weighting, Weighting::time);
  // (Along the line the robot's projection moves a little unevenly where it cuts inside a
  // corner: the comparison is to 1 %.)
  EXPECT_NEAR(*a.primary.overall.rmse_mm, *b.primary.overall.rmse_mm, 0.01 * *b.primary.overall.rmse_mm);
  EXPECT_NEAR(*a.primary.overall.mean_abs_mm, *b.primary.overall.mean_abs_mm, 0.01 * *b.primary.overall.mean_abs_mm);
  EXPECT_NEAR(a.primary.overall.span, b.primary.overall.span * 150.0, 0.01 * a.primary.overall.span)
      << "mm travelled at 150 mm/s";
  EXPECT_EQ(*a.primary.overall.max_abs_mm, *b.primary.overall.max_abs_mm);
  // What has no meaning without a clock is null, and Table I and metrics.json say so.
  const nlohmann::json j = metrics_to_json(a, {"run", "untimed.csv", "course.csv"});
  EXPECT_EQ(j["weighting"], "distance");
  EXPECT_TRUE(j["duration_s"].is_null());
  EXPECT_TRUE(j["overall"]["iae_mm_s"].is_null());
  EXPECT_TRUE(j["overall"]["time_s"].is_null());
  EXPECT_NEAR(j["overall"]["travel_mm"].get<double>(), a.primary.overall.span, 1e-9);
  EXPECT_NEAR(j["overall"]["abs_area_mm2"].get<double>(), a.primary.overall.abs_integral, 1e-9);
  EXPECT_EQ(metrics_to_json(metrics_from_json(j, "m.json"), {"run", "untimed.csv", "course.csv"}), j)
      << "read back as written";
  const ResultsTable table = build_results_table({a, b}, {"untimed", "timed"}, track);
  const auto row = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(table.metric_names.begin(), table.metric_names.end(), name) -
                                    table.metric_names.begin());
  };
  ASSERT_LT(row("Overall IAE"), table.cells.size());
  EXPECT_EQ(table.cells[row("Overall IAE")][0], "N/A (no clock)");
  EXPECT_NE(table.cells[row("Overall IAE")][1].find("mm·s"), std::string::npos);
  ASSERT_LT(row("Weighting"), table.cells.size());
  EXPECT_EQ(table.cells[row("Weighting")][0], "distance travelled");
  EXPECT_EQ(table.cells[row("Weighting")][1], "time");
  ASSERT_LT(row("Max Error: Corner"), table.cells.size()) << "a segmented course's turn row is its corners";
  EXPECT_NE(regions_to_markdown(a).find("weighted by distance travelled along the line"), std::string::npos);
}

// A log without a pose or a clock: the distance travelled (s_mm, a plain name for
// s_odom_mm) and the robot's own error estimate at each, weighted by that distance.
TEST(UserCourses, ALogOfDistanceAndTheRobotsOwnErrorIsWeightedByDistance) {
  test::TempDir dir;
  std::string csv = "s_mm,e_est_mm\n";
  for (int k = 0; k <= 200; ++k) csv += format("%d,%g\n", 10 * k, k < 100 ? 1.0 : 3.0);  // 1 mm, then 3 mm from 1000 on
  const Track track = track_from_json(
      nlohmann::json::parse(
          R"({"name": "line", "start": {"x_mm": 0, "y_mm": 0}, "pieces": [{"kind": "straight", "length_mm": 2000}]})"),
      "line.json");
  const RunMetrics m = test::analyze_file(dir.write("odo.csv", csv), track, {}).metrics;
  EXPECT_EQ(m.weighting, Weighting::distance);
  EXPECT_EQ(m.s_source, "s_odom_mm");
  EXPECT_EQ(m.primary.channel, Channel::estimated);
  // 990 mm at 1 mm, the 10 mm from 990 to 1000 rising to 3, then 1000 mm at 3.
  const double sq = 990 * 1.0 + 10 * (1 + 9) / 2.0 + 1000 * 9.0;
  EXPECT_NEAR(*m.primary.overall.rmse_mm, std::sqrt(sq / 2000), 1e-9);
  EXPECT_NEAR(m.primary.overall.span, 2000, 1e-9);
}

// Without a clock the line counts as lost over a distance travelled (--lost-distance-mm),
// not a time: a robot off the line for 100 mm of travel has lost it, one off for 45 mm not.
TEST(UserCourses, WithoutAClockTheLineIsLostOverADistance) {
  const Track track = track_from_json(
      nlohmann::json::parse(
          R"({"name": "line", "start": {"x_mm": 0, "y_mm": 0}, "pieces": [{"kind": "straight", "length_mm": 2000}]})"),
      "line.json");
  const auto run_off_for = [&](double off_mm) {
    TelemetryTable log;
    log.add_column("x_mm"), log.add_column("y_mm");
    for (double x = 0; x <= 2000; x += 5)
      log.columns[0].push_back(x), log.columns[1].push_back(x >= 1000 && x < 1000 + off_mm ? 60 : 1);
    return test::analyze_table(log, track, {}, "off.csv");
  };
  const RunMetrics lost = run_off_for(100), kept = run_off_for(45);
  EXPECT_EQ(lost.status, RunStatus::track_lost);
  EXPECT_NE(lost.status_reason.find("line lost over 65 mm travelled from s = 1000 mm"), std::string::npos)
      << lost.status_reason;
  EXPECT_EQ(kept.status, RunStatus::completed) << kept.status_reason;
  MetricsOptions longer;
  longer.lost_distance_mm = 150;
  AnalysisOptions opt;
  opt.metrics = longer;
  TelemetryTable log;
  log.add_column("x_mm"), log.add_column("y_mm");
  for (double x = 0; x <= 2000; x += 5)
    log.columns[0].push_back(x), log.columns[1].push_back(x >= 1000 && x < 1100 ? 60 : 1);
  EXPECT_EQ(test::analyze_table(log, track, opt, "off.csv").status, RunStatus::completed) << "100 mm is within 150";
  // A window of time means nothing without a clock: refused, saying so.
  AnalysisOptions trimmed;
  trimmed.align.t_start_s = 2;
  try {
    test::analyze_table(log, track, trimmed, "off.csv");
    FAIL() << "--t-start accepted for a log without a clock";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("off.csv: `t_start`/`t_end` need a clock"), std::string::npos) << e.what();
  }
}

// Bad courses: too few points refused in one line naming the file; repeated points dropped
// with a note; a course that crosses itself noted, and a run over it scored by progress.
TEST(UserCourses, BadCoursesAreRefusedOrMendedAndSaySo) {
  test::TempDir dir;
  const auto refusal = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string one = dir.write("one.csv", "x_mm,y_mm\n5,5\n5,5\n5,5\n");
  EXPECT_EQ(refusal([&] { load_track_file(one); }),
            one + ": a track of points needs at least two distinct points (got 1 of 3)");
  const std::string json_one =
      dir.write("one.json", R"({"pieces": [{"kind": "polyline", "points_mm": [[0, 0], [0, 0]]}]})");
  EXPECT_EQ(refusal([&] { load_track_file(json_one); }),
            json_one + ": /pieces/0/points_mm: a polyline needs at least two distinct points (got 1 of 2)");
  const Track mended = load_track_file(dir.write("rep.csv", "x_mm,y_mm\n0,0\n0,0\n100,0\n100,0.0004\n200,0\n"));
  ASSERT_EQ(mended.load_notes.size(), 1u);
  EXPECT_EQ(mended.load_notes[0], dir.file("rep.csv") + ": 2 points repeat the one before them (dropped): 2, 4");
  EXPECT_NEAR(mended.length_mm, 200, 1e-9);
  const Track json_mended = load_track_file(
      dir.write("rep.json", R"({"pieces": [{"kind": "polyline", "points_mm": [[0, 0], [50, 0], [50, 0], [90, 0]]}]})"));
  ASSERT_EQ(json_mended.load_notes.size(), 1u);
  EXPECT_EQ(json_mended.load_notes[0],
            dir.file("rep.json") + ": /pieces/0/points_mm: point 3 repeats the one before it (dropped)");

  // A bow tie: the first and third legs cross at (200, 200).
  const std::string bow = dir.write("bow.csv", "x_mm,y_mm\n0,0\n400,400\n400,0\n0,400\n");
  const Track tie = load_track_file(bow);
  EXPECT_TRUE(tie.load_notes.empty());
  const std::vector<TrackCrossing> crossings = find_track_crossings(tie);
  ASSERT_EQ(crossings.size(), 1u);
  EXPECT_NEAR(crossings[0].at.x_mm, 200, 1e-6);
  EXPECT_NEAR(crossings[0].at.y_mm, 200, 1e-6);
  EXPECT_NEAR(crossings[0].s_first_mm, 200 * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(crossings[0].s_second_mm, 400 * std::sqrt(2.0) + 400 + 200 * std::sqrt(2.0), 1e-6);
  // Driven 2 mm to the left of the line every 10 mm, through the crossing twice: each sample
  // on its own leg, so s only grows and every offset is the 2 mm.
  Course c;
  c.start = {0, 0, kPi / 4};
  c.pieces = {{CoursePiece::straight, 400 * std::sqrt(2.0), 0},
              {CoursePiece::vertex, 0, -135 * kDeg},
              {CoursePiece::straight, 400, 0},
              {CoursePiece::vertex, 0, -135 * kDeg},
              {CoursePiece::straight, 400 * std::sqrt(2.0), 0}};
  TelemetryTable log;
  for (const char* col : {"t_s", "x_mm", "y_mm"}) log.add_column(col);
  for (double s = 0; s <= c.length(); s += 10) {
    double x, y;
    c.point_beside(s, 2, x, y);
    log.columns[0].push_back(s / 100), log.columns[1].push_back(x), log.columns[2].push_back(y);
  }
  const AlignedRun run = align_telemetry(log, tie, {}, "bow-run.csv");
  for (std::size_t i = 1; i < run.s_mm.size(); ++i) {
    EXPECT_GT(run.s_mm[i], run.s_mm[i - 1] - 1e-6) << "sample " << i << ": by progress, not by the nearer leg";
  }
  const RunMetrics m = compute_run_metrics(run, tie, {});
  EXPECT_NEAR(*m.primary.overall.max_abs_mm, 2.0, 1e-6);
}

}  // namespace
}  // namespace magnav
