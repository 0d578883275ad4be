// Invariants of the analysis that hold for any log on any track, checked on random courses
// and motions generated from the tests' own geometry (tests/support/course_geometry.hpp,
// which shares no code with core/track): the robot is scored at its true offset however it
// moves (forward, backing up at up to 1 m/s, standing, in any time step), and moving the
// log and track together, changing units, resampling, shifting the clock or driving the
// run the other way round changes what it should and nothing else.
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "analysis/analyze.hpp"
#include "analysis/deviation.hpp"
#include "analysis/metrics_json.hpp"
#include "core/format.hpp"
#include "core/track_file.hpp"
#include "core/track_json.hpp"
#include "tests/support/analysis_calls.hpp"
#include "tests/support/course_geometry.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

using test::Course;
using test::CoursePiece;

// A motion along a course: arc length and offset (left positive) at each sample time.
struct Motion {
  std::vector<double> t, s, e;
};

// Phases of random length (0.3-1.2 s) each driving at a random speed, forward (to
// 0.8 m/s), standing or backing up (to 1 m/s), joined by 0.1 s ramps; the offset wanders
// smoothly within +-3 mm. Starts at s0 and stops at the course's end.
Motion random_motion(std::mt19937& rng, double length, double dt, double s0 = 0.0) {
  std::uniform_real_distribution<double> unit(0, 1);
  Motion m;
  double t = 0, s = s0, v = 0, target = 400, phase_end = 0.5;
  const double a = unit(rng) * 2, b = 0.5 + unit(rng) * 2, c = unit(rng) * 6;
  while (s < length && t < 120) {
    m.t.push_back(t), m.s.push_back(s), m.e.push_back(2.0 * std::sin(a + b * t) + std::sin(c + 0.37 * s / 10));
    if (t >= phase_end) {
      const double pick = unit(rng);
      target = pick < 0.55 ? 150 + 650 * unit(rng) : (pick < 0.7 ? 0.0 : -(100 + 900 * unit(rng)));
      if (s < 150 && target < 0) target = -target;  // not far behind the start
      phase_end = t + 0.3 + 0.9 * unit(rng);
    }
    const double step = (target - v) * std::min(1.0, dt / 0.1);
    v += step;
    s += v * dt;
    t += dt;
  }
  return m;
}

TelemetryTable pose_log(const Course& course, const Motion& m, bool with_time = true) {
  TelemetryTable log;
  if (with_time) log.add_column("t_s");
  const int cx = log.add_column("x_mm"), cy = log.add_column("y_mm");
  for (std::size_t i = 0; i < m.t.size(); ++i) {
    double x, y;
    course.point_beside(m.s[i], m.e[i], x, y);
    if (with_time) log.columns[0].push_back(m.t[i]);
    log.columns[static_cast<std::size_t>(cx)].push_back(x);
    log.columns[static_cast<std::size_t>(cy)].push_back(y);
  }
  return log;
}

Track load(const test::TempDir& dir, const Course& c, const std::string& name, const SegmentRule& rule = {}) {
  return load_track_file(dir.write(name + ".json", c.json(name)), rule);
}

// metrics.json flattened to its numbers, path by path.
void flatten(const nlohmann::json& j, const std::string& path, std::map<std::string, double>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), path + "/" + it.key(), out);
  } else if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k) flatten(j[k], path + "/" + std::to_string(k), out);
  } else if (j.is_number()) {
    out[path] = j.get<double>();
  } else if (j.is_null()) {
    out[path] = NAN;
  }
}
std::map<std::string, double> numbers_of(const RunMetrics& m) {
  std::map<std::string, double> out;
  flatten(metrics_to_json(m, {"run", "log.csv", "track.json"}), "", out);
  return out;
}

// Every number of a's metrics.json equals b's, to `tol` (relative to 1 mm or the value),
// except paths `skip` says to leave out; the same paths in both.
void expect_same_numbers(
    const RunMetrics& a, const RunMetrics& b, double tol, const std::string& what,
    const std::function<bool(const std::string&)>& skip = [](const std::string&) { return false; }) {
  const auto na = numbers_of(a), nb = numbers_of(b);
  ASSERT_EQ(na.size(), nb.size()) << what;
  std::size_t compared = 0;
  for (const auto& [path, va] : na) {
    ASSERT_TRUE(nb.count(path)) << what << ": " << path;
    if (skip(path)) continue;
    const double vb = nb.at(path);
    ++compared;
    if (std::isnan(va) || std::isnan(vb)) {
      EXPECT_EQ(std::isnan(va), std::isnan(vb)) << what << ": " << path;
      continue;
    }
    EXPECT_NEAR(va, vb, tol * std::max(1.0, std::abs(va))) << what << ": " << path;
  }
  EXPECT_GT(compared, 50u) << what << ": the comparison covers the segments";
}

// The issue's log: a straight 2000 mm line from the origin, the robot 1 mm left of it every
// 15 ms: still at x = 30 mm for 1 s, back to x = -110 mm over 0.7 s (a cosine profile,
// peak 0.31 m/s), still for 0.5 s, then forward at 0.8 m/s to x = 1900.
TEST(AnalysisInvariants, TheRobotThatRollsBackBeforeItDrivesOffIsScoredAtItsTrueOffset) {
  TelemetryTable log;
  for (const char* c : {"t_s", "x_mm", "y_mm"}) log.add_column(c);
  const auto add = [&](double x) {
    log.columns[0].push_back(0.015 * static_cast<double>(log.columns[0].size()));
    log.columns[1].push_back(x);
    log.columns[2].push_back(1.0);
  };
  for (int i = 0; i < 67; ++i) add(30);
  for (int i = 1; i <= 47; ++i) add(30 - 140 * (1 - std::cos(kPi * i / 47.0)) / 2);
  for (int i = 0; i < 33; ++i) add(-110);
  for (double x = -110; x < 1900;) add(x = std::min(1900.0, x + 800 * 0.015));
  std::size_t behind = 0;
  for (double x : log.columns[1]) behind += x < 0;
  const Track track = track_from_json(
      nlohmann::json::parse(
          R"({"name": "line", "start": {"x_mm": 0, "y_mm": 0}, "pieces": [{"kind": "straight", "length_mm": 2000}]})"),
      "line.json");
  const RunMetrics m = test::analyze_table(log, track, {}, "robot.csv");
  ASSERT_TRUE(m.primary.overall.max_abs_mm.has_value());
  EXPECT_NEAR(*m.primary.overall.max_abs_mm, 1.0, 1e-9) << "never more than 1 mm from the line";
  EXPECT_NEAR(*m.primary.overall.rmse_mm, 1.0, 1e-9);
  EXPECT_EQ(m.outside.before_start, behind) << "each sample behind the start left out, none scored";
  EXPECT_EQ(m.samples_scored, log.rows() - behind);
  EXPECT_EQ(m.projection.off_perpendicular, 0u);
  EXPECT_EQ(m.projection.samples, log.rows() - behind);
}

// The largest excursion's shape, against an error profile written here: along a straight
// line, a bump of +9 mm peaking at x = 800, a swing back to -2 mm, then a second, smaller
// bump of 5 mm later on. The peak is where the bump's top is, the swing back is 2 mm, and the
// excursion has died below a quarter of the peak (2.25 mm) where the profile says.
TEST(AnalysisInvariants, TheLargestExcursionIsPlacedAndItsSwingBackAndDecayMeasured) {
  const auto e_at = [](double x) {
    if (x >= 700 && x <= 900) return 9.0 * std::sin(kPi * (x - 700) / 200);   // top at 800, down at 900
    if (x > 900 && x <= 1000) return -2.0 * std::sin(kPi * (x - 900) / 100);  // back to -2 at 950
    if (x >= 1400 && x <= 1500) return 5.0 * std::sin(kPi * (x - 1400) / 100);
    return 0.0;
  };
  TelemetryTable log;
  for (const char* c : {"t_s", "x_mm", "y_mm"}) log.add_column(c);
  for (int i = 0; i <= 1900; ++i) {
    log.columns[0].push_back(0.01 * i);
    log.columns[1].push_back(i);
    log.columns[2].push_back(e_at(i));
  }
  const Track track = track_from_json(
      nlohmann::json::parse(
          R"({"name": "line", "start": {"x_mm": 0, "y_mm": 0}, "pieces": [{"kind": "straight", "length_mm": 2000}]})"),
      "line.json");
  const RunMetrics m = test::analyze_table(log, track, {}, "robot.csv");
  const ErrorStats& all = m.primary.overall;
  ASSERT_TRUE(all.peak_at_mm.has_value());
  EXPECT_NEAR(*all.peak_at_mm, 800, 1e-9);
  EXPECT_NEAR(*all.rebound_mm, 2.0, 1e-9);
  // Above 2.25 mm after the peak until sin(pi (x - 700) / 200) = 0.25 on the way down; the
  // later 5 mm bump rises above it again, up to 5 sin(pi (x - 1400) / 100) = 2.25.
  const double last_above = 1500 - 100 * std::asin(0.25 / (5.0 / 9.0)) / kPi;
  EXPECT_NEAR(*all.settle_mm, std::floor(last_above) - 800, 1e-9);
  // Written and read back by name.
  const nlohmann::json j = metrics_to_json(m, RunInputs{});
  EXPECT_NEAR(j["overall"]["peak_at_mm"].get<double>(), 800, 1e-9);
  EXPECT_NEAR(j["overall"]["rebound_mm"].get<double>(), 2.0, 1e-9);
  // The log stopped at x = 860, the bump still at 9 sin(0.8 pi) = 5.3 mm, above a quarter of
  // its peak: the decay and any swing back lie past the log, so neither is measured, not
  // read as the log's length or as a swing of 0.
  TelemetryTable cut = log;
  for (auto& c : cut.columns) c.resize(861);
  const Track to_860 = track_from_json(
      nlohmann::json::parse(
          R"({"name": "line", "start": {"x_mm": 0, "y_mm": 0}, "pieces": [{"kind": "straight", "length_mm": 860}]})"),
      "line.json");
  const ErrorStats short_run = test::analyze_table(cut, to_860, {}, "robot.csv").primary.overall;
  ASSERT_TRUE(short_run.peak_at_mm.has_value());
  EXPECT_NEAR(*short_run.peak_at_mm, 800, 1e-9);
  EXPECT_FALSE(short_run.settle_mm.has_value());
  EXPECT_FALSE(short_run.rebound_mm.has_value());
  EXPECT_TRUE(metrics_to_json(test::analyze_table(cut, to_860, {}, "robot.csv"), RunInputs{})["overall"]["settle_mm"]
                  .is_null());
}

// On random courses with vertices and arcs, random motions backing up at up to 1 m/s in
// time steps of 5-40 ms: every sample beside the line (away from a vertex, where its inside
// is nearer the other leg) is placed at its true arc length and offset, and every scored
// offset is square to the line.
TEST(AnalysisInvariants, EverySampleIsScoredAtItsTrueOffsetHoweverTheRobotMoves) {
  std::mt19937 rng(33);
  test::TempDir dir;
  std::uniform_real_distribution<double> step(0.005, 0.04);
  for (int trial = 0; trial < 12; ++trial) {
    const Course course = test::random_course(rng);
    const double dt = step(rng);
    const Motion m = random_motion(rng, course.length(), dt);
    const Track track = load(dir, course, "course" + std::to_string(trial));
    const AlignedRun run = align_telemetry(pose_log(course, m), track, {}, "robot.csv");
    const std::vector<double> vertices = course.vertices();
    std::size_t checked = 0, backward = 0;
    for (std::size_t i = 0; i < m.t.size(); ++i) {
      const bool near_vertex =
          std::any_of(vertices.begin(), vertices.end(), [&](double v) { return std::abs(m.s[i] - v) < 10; });
      if (near_vertex || m.s[i] < 1 || m.s[i] > course.length() - 1) continue;
      ASSERT_EQ(run.place[i], Placement::on_track) << "trial " << trial << " sample " << i << " s " << m.s[i];
      EXPECT_NEAR(run.s_mm[i], m.s[i], 1e-6) << "trial " << trial << " sample " << i;
      EXPECT_NEAR(run.e_mm[i], m.e[i], 1e-6) << "trial " << trial << " sample " << i;
      ++checked;
      backward += i > 0 && m.s[i] < m.s[i - 1] - 0.5 * 1000 * dt;  // backing up faster than 0.5 m/s
    }
    EXPECT_GT(checked, m.t.size() / 2) << "trial " << trial;
    EXPECT_EQ(run.projection.off_perpendicular, 0u) << "trial " << trial;
    if (trial == 0) {
      EXPECT_GT(backward, 5u) << "the motions do back up fast";
    }
  }
}

// A robot that stops and turns on the spot swings its sensor, 80 mm ahead of the axle,
// round a circle: behind the axle, beside it, ahead again. The sensor's place along the
// line follows it round (back 160 mm and forward again), its offset is where it is.
TEST(AnalysisInvariants, ASensorSwungRoundByARobotTurningOnTheSpotIsFollowed) {
  const Track track = track_from_json(
      nlohmann::json::parse(
          R"({"name": "line", "start": {"x_mm": 0, "y_mm": 0}, "pieces": [{"kind": "straight", "length_mm": 2000}]})"),
      "line.json");
  TelemetryTable log;
  for (const char* c : {"t_s", "sx_mm", "sy_mm"}) log.add_column(c);
  std::vector<double> x_true, y_true;
  const auto add = [&](double t, double x, double y) {
    log.columns[0].push_back(t), log.columns[1].push_back(x), log.columns[2].push_back(y);
    x_true.push_back(x), y_true.push_back(y);
  };
  double t = 0;
  for (; t < 2; t += 0.01) add(t, 80 + 300 * t, 2);  // drives to x = 680
  for (double a = 0; a < 2 * kPi; a += 0.05, t += 0.01)
    add(t, 600 + 80 * std::cos(a), 80 * std::sin(a));               // spins once in 1.3 s
  for (double x = 680; x < 2000; x += 3, t += 0.01) add(t, x, -1);  // and drives on
  const AlignedRun run = align_telemetry(log, track, {}, "spin.csv");
  for (std::size_t i = 0; i < x_true.size(); ++i) {
    ASSERT_EQ(run.place[i], Placement::on_track) << i;
    EXPECT_NEAR(run.s_mm[i], x_true[i], 1e-9) << i;
    EXPECT_NEAR(run.e_mm[i], y_true[i], 1e-9) << i;
  }
  EXPECT_EQ(run.projection.off_perpendicular, 0u);
}

// Rotating and translating log and track together changes no figure at all (the track a
// CSV of points here, so that its segments are found from the points again).
TEST(AnalysisInvariants, MovingLogAndTrackTogetherChangesNoMetric) {
  std::mt19937 rng(7);
  test::TempDir dir;
  for (int trial = 0; trial < 4; ++trial) {
    const Course course = test::random_course(rng);
    const Motion m = random_motion(rng, course.length(), 0.02);
    const double rad = 0.3 + trial, dx = 5000.0 * trial - 2000, dy = -3000.0 + 1500 * trial;
    const Course moved = course.moved(rad, dx, dy);
    const RunMetrics a = test::analyze_table(pose_log(course, m), load(dir, course, "a"), {}, "a.csv");
    const RunMetrics b = test::analyze_table(pose_log(moved, m), load(dir, moved, "b"), {}, "b.csv");
    EXPECT_FALSE(a.primary.segments.empty());
    expect_same_numbers(a, b, 1e-7, "trial " + std::to_string(trial));
  }
}

// The same log in metres and in millimetres (and its clock in ms) gives the same mm figures.
TEST(AnalysisInvariants, TheSameLogInMetresGivesTheSameMillimetreFigures) {
  std::mt19937 rng(11);
  test::TempDir dir;
  const Course course = test::random_course(rng);
  const Motion m = random_motion(rng, course.length(), 0.01);
  const TelemetryTable mm = pose_log(course, m);
  std::string metres = "t_ms,x_m,y_m\n", millimetres = "t_s,x_mm,y_mm\n";
  for (std::size_t i = 0; i < mm.rows(); ++i) {
    metres += format("%.17g,%.17g,%.17g\n", mm.columns[0][i] * 1000, mm.columns[1][i] / 1000, mm.columns[2][i] / 1000);
    millimetres += format("%.17g,%.17g,%.17g\n", mm.columns[0][i], mm.columns[1][i], mm.columns[2][i]);
  }
  const Track track = load(dir, course, "course");
  const RunMetrics a = test::analyze_file(dir.write("mm.csv", millimetres), track, {}).metrics;
  const RunMetrics b = test::analyze_file(dir.write("m.csv", metres), track, {}).metrics;
  expect_same_numbers(a, b, 1e-9, "metres");
}

// Shifting the clock changes only the times.
TEST(AnalysisInvariants, ShiftingTheClockChangesOnlyTheTimes) {
  std::mt19937 rng(5);
  test::TempDir dir;
  const Course course = test::random_course(rng);
  const Motion m = random_motion(rng, course.length(), 0.01);
  TelemetryTable shifted = pose_log(course, m);
  for (double& t : shifted.columns[0]) t += 86400.0;  // a day on
  const Track track = load(dir, course, "course");
  const RunMetrics a = test::analyze_table(pose_log(course, m), track, {}, "a.csv");
  const RunMetrics b = test::analyze_table(shifted, track, {}, "b.csv");
  // Intervals of the shifted clock differ by its rounding (86400 s holds 1e-11 s).
  expect_same_numbers(a, b, 1e-6, "shifted");
}

// Resampling a smooth run at twice or half the rate moves the time-weighted figures by
// less than the trapezoid rule's own error: for e = A sin(w t), the integral of e^2 over T
// is off by at most T dt^2 A^2 w^2 / 3 (its second derivative is at most 4 A^2 w^2), plus
// one step at each end of a set; the max by at most A w dt (the peak lies between samples).
TEST(AnalysisInvariants, ResamplingMovesTimeWeightedFiguresByLessThanTheTrapezoidError) {
  std::mt19937 rng(21);
  test::TempDir dir;
  const Course course = test::random_course(rng, /*vertices=*/false);  // e is the true distance everywhere
  const Track track = load(dir, course, "course");
  const double A = 3.0, w = 1.7, v = 180.0;
  const auto run_at = [&](double dt) {
    Motion m;
    for (double t = 0; v * t <= course.length(); t += dt)
      m.t.push_back(t), m.s.push_back(v * t), m.e.push_back(A * std::sin(w * t));
    return test::analyze_table(pose_log(course, m), track, {}, "r.csv");
  };
  const double dt = 0.01;
  const RunMetrics base = run_at(dt);
  for (const double factor : {0.5, 2.0}) {
    const RunMetrics r = run_at(dt * factor);
    const double coarse = dt * std::max(1.0, factor);
    const auto check = [&](const ErrorStats& a, const ErrorStats& b, const std::string& what) {
      const double T = std::min(a.span, b.span);
      const double sq_bound = coarse * coarse * A * A * w * w / 3 + 2 * coarse * A * A / T;
      EXPECT_NEAR(*a.rmse_mm * *a.rmse_mm, *b.rmse_mm * *b.rmse_mm, sq_bound) << what;
      EXPECT_NEAR(*a.mean_abs_mm, *b.mean_abs_mm, coarse * coarse * A * w * w / 12 + 2 * coarse * A / T) << what;
      EXPECT_NEAR(*a.max_abs_mm, *b.max_abs_mm, A * w * coarse) << what;
    };
    check(base.primary.overall, r.primary.overall, "overall x" + format("%g", factor));
    ASSERT_EQ(base.primary.segments.size(), r.primary.segments.size());
    for (std::size_t k = 0; k < r.primary.segments.size(); ++k) {
      check(base.primary.segments[k].stats, r.primary.segments[k].stats,
            r.primary.segments[k].name + format(" x%g", factor));
    }
  }
}

// The run driven the other way on the same line (the reversed track, the log reversed in
// time) gives the same |e| figures: overall, and segment by mirrored segment (with a
// corner window as long before the turn as after it, so that the segments mirror).
TEST(AnalysisInvariants, TheRunDrivenInReverseGivesTheSameAbsoluteErrorFigures) {
  std::mt19937 rng(3);
  test::TempDir dir;
  SegmentRule symmetric;
  symmetric.corner_before_mm = symmetric.corner_after_mm = 100.0;
  for (int trial = 0; trial < 4; ++trial) {
    const Course course = test::random_course(rng);
    Motion m = random_motion(rng, course.length(), 0.015);
    m.t.push_back(m.t.back() + 0.015), m.s.push_back(course.length()), m.e.push_back(m.e.back());  // ends on the end
    Motion back;
    for (std::size_t i = m.t.size(); i-- > 0;)
      back.t.push_back(m.t.back() - m.t[i]), back.s.push_back(m.s[i]), back.e.push_back(m.e[i]);
    const Course reversed = course.reversed();
    const Track forward_track = load(dir, course, "forward", symmetric),
                reverse_track = load(dir, reversed, "reverse", symmetric);
    const RunMetrics a = test::analyze_table(pose_log(course, m), forward_track, {}, "a.csv");
    const RunMetrics b = test::analyze_table(pose_log(course, back), reverse_track, {}, "b.csv");
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_EQ(a.status, RunStatus::completed) << what << ": " << a.status_reason;
    ASSERT_EQ(b.status, RunStatus::completed) << what << ": " << b.status_reason;
    const auto same_abs = [&](const ErrorStats& x, const ErrorStats& y, const std::string& where) {
      EXPECT_EQ(x.samples, y.samples) << where;
      EXPECT_NEAR(*x.max_abs_mm, *y.max_abs_mm, 1e-6) << where;
      EXPECT_NEAR(*x.rmse_mm, *y.rmse_mm, 1e-6) << where;
      EXPECT_NEAR(*x.mean_abs_mm, *y.mean_abs_mm, 1e-6) << where;
      EXPECT_NEAR(*x.median_abs_mm, *y.median_abs_mm, 1e-6) << where;
      EXPECT_NEAR(x.abs_integral, y.abs_integral, 1e-6 * std::max(1.0, x.abs_integral)) << where;
      EXPECT_NEAR(*x.mean_signed_mm, -*y.mean_signed_mm, 1e-6) << where << ": left is right the other way";
    };
    same_abs(a.primary.overall, b.primary.overall, what + " overall");
    const auto& sa = a.primary.segments;
    const auto& sb = b.primary.segments;
    ASSERT_EQ(sa.size(), sb.size()) << what;
    for (std::size_t k = 0; k < sa.size(); ++k) {
      const SegmentMetrics& x = sa[k];
      const SegmentMetrics& y = sb[sb.size() - 1 - k];
      const std::string where = what + " " + x.name + " / " + y.name;
      EXPECT_EQ(x.kind, y.kind) << where;
      EXPECT_NEAR(x.s_start_mm, course.length() - y.s_end_mm, 1e-6) << where;
      if (x.stats.samples > 0) same_abs(x.stats, y.stats, where);
    }
  }
}

// The analysis on one core or two: a log long enough for every stage to share its work out
// (a 13 MB CSV read in two halves, 230,000 poses aligned in chunks, the metrics and the
// deviation rows on two threads) gives the very same bytes with Parallelism{1}, which
// starts no thread.
TEST(AnalysisInvariants, OneCoreOrTwoGiveTheSameBytes) {
  const double R = 400.0;
  Track circle = build_track("circle", Pose2{{0.0, 0.0}, 0.0}, {PieceSpec{PieceKind::arc, 2.0 * kPi * R, 2.0 * kPi}});
  circle.closed = true;
  circle.regions = {{"first half", RegionKind::curve, 0.0, kPi * R, {}},
                    {"second half", RegionKind::curve, kPi * R, 2.0 * kPi * R, {}}};
  TelemetryTable log;
  for (const char* c : {"t_s", "sx_mm", "sy_mm", "heading_rad", "e_est_mm", "pitch_deg"}) log.add_column(c);
  for (int i = 0; i < 230000; ++i) {
    const double t = 0.005 * i, s = 140.0 * t, e = 3.0 * std::sin(s / 150.0) + 0.4 * std::sin(7.0 * t);
    const Pose2 p = track_pose_at(circle, std::fmod(s, circle.length_mm));
    const Vec2 q = p.position + e * left_normal(p.heading_rad);
    const double row[] = {t, q.x_mm, q.y_mm, p.heading_rad, e + 0.1, 0.5 * std::sin(t)};
    for (std::size_t c = 0; c < 6; ++c) log.columns[c].push_back(std::round(row[c] * 1e4) / 1e4);
  }
  test::TempDir dir;
  write_telemetry_csv(dir.file("long.csv"), log);
  AnalysisOptions one, two;
  one.parallelism.threads = 1;
  const AnalysedRun a = test::analyze_file(dir.file("long.csv"), circle, one);
  const AnalysedRun b = test::analyze_file(dir.file("long.csv"), circle, two);
  EXPECT_EQ(a.aligned.redone_samples, 0u) << "one core aligns in one pass";
  EXPECT_GT(b.aligned.redone_samples, 0u) << "two cores align in chunks";
  EXPECT_EQ(metrics_to_json(a.metrics, {}).dump(), metrics_to_json(b.metrics, {}).dump());
  ASSERT_EQ(a.aligned.s_mm.size(), b.aligned.s_mm.size());
  for (std::size_t i = 0; i < a.aligned.s_mm.size(); ++i) {
    ASSERT_EQ(a.aligned.s_mm[i], b.aligned.s_mm[i]) << i;
    ASSERT_TRUE(a.aligned.e_mm[i] == b.aligned.e_mm[i] ||
                (std::isnan(a.aligned.e_mm[i]) && std::isnan(b.aligned.e_mm[i])))
        << i;
  }
  write_deviation_csv(dir.file("one.csv"), a.aligned, a.scored_along, one.parallelism);
  write_deviation_csv(dir.file("two.csv"), b.aligned, b.scored_along, two.parallelism);
  EXPECT_EQ(test::slurp(dir.file("one.csv")), test::slurp(dir.file("two.csv")));
}

}  // namespace
}  // namespace magnav
