// Logs of robots this project did not write: their own units, names and rates, rolling
// back behind the start, running past the end, loops driven lap after lap. The tracks and
// the logs are built here from the test's own geometry (a rounded square written out
// analytically), and every figure is checked against what the test knows it put in, not
// against the library's projection.
#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/analyze.hpp"
#include "analysis/deviation.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/track_file.hpp"
#include "core/track_json.hpp"
#include "tests/support/analysis_calls.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

// A square with rounded corners: four 600 mm sides joined by quarter circles of radius
// 200 mm, driven counter-clockwise from the origin heading +x.
constexpr double kSide = 600, kRadius = 200;
const double kQuarter = kPi / 2 * kRadius, kLap = 4 * (kSide + kQuarter);

struct Pose {
  double x, y, heading;
};

// The centreline at arc length s, by the test's own arithmetic. Before 0 and past the end
// of an open layout it runs on along the end tangent.
Pose centre(double s) {
  if (s < 0) return {s, 0, 0};
  const int k = std::min(3, static_cast<int>(std::floor(s / (kSide + kQuarter))));
  const double d = s - k * (kSide + kQuarter), h0 = k * kPi / 2;
  // Side k starts at (sx, sy); corner k turns about (cx, cy).
  const double sx[] = {0, kSide + kRadius, kSide, -kRadius}, sy[] = {0, kRadius, kSide + 2 * kRadius, kSide + kRadius};
  const double cx[] = {kSide, kSide, 0, 0}, cy[] = {kRadius, kSide + kRadius, kSide + kRadius, kRadius};
  if (d <= kSide) return {sx[k] + d * std::cos(h0), sy[k] + d * std::sin(h0), h0};
  const double h = h0 + (d - kSide) / kRadius;
  return {cx[k] + kRadius * std::sin(h), cy[k] - kRadius * std::cos(h), h};
}

// The centreline, for s over laps on the loop or past the end of the open square.
Pose centre_at(double s, bool closed) {
  if (closed) return centre(std::fmod(std::fmod(s, kLap) + kLap, kLap));
  if (s > kLap) {
    const Pose end = centre(kLap - 1e-9);
    return {end.x + (s - kLap) * std::cos(end.heading), end.y + (s - kLap) * std::sin(end.heading), end.heading};
  }
  return centre(s);
}

std::string square_json(bool closed) {
  std::string pieces;
  for (int k = 0; k < 4; ++k) {
    pieces += format(
        R"({"kind": "straight", "length_mm": %g}, {"kind": "arc", "direction": "left", "angle_deg": 90, "radius_mm": %g})",
        kSide, kRadius);
    if (k < 3) pieces += ", ";
  }
  return std::string(R"({"name": "square", "start": {"x_mm": 0, "y_mm": 0, "heading_deg": 0},)") +
         (closed ? R"("closed": true,)" : "") + R"("pieces": [)" + pieces + R"(],
    "regions": [{"name": "side 1", "kind": "straight", "s_start_mm": 100, "s_end_mm": 500},
                {"name": "corner 1", "kind": "curve", "s_start_mm": 600, "s_end_mm": 914.1592653589793},
                {"name": "side 2", "kind": "straight", "s_start_mm": 914.1592653589793, "s_end_mm": 1514.1592653589793}]})";
}

// A log: the sensor at arc length s(t), e(s) to the left of the line, every dt.
struct LogSpec {
  bool closed = false;
  double dt_s = 0.01;
  double t_end_s = 30;
  std::function<double(double t)> s_of_t;
  std::function<double(double s)> e_of_s = [](double s) { return 3 * std::sin(s / 97); };
  double heading_offset_rad = 0;
};

TelemetryTable make_log(const LogSpec& spec) {
  TelemetryTable t;
  for (const char* c : {"t_s", "sx_mm", "sy_mm", "heading_rad"}) t.add_column(c);
  for (int i = 0; i * spec.dt_s <= spec.t_end_s + 1e-9; ++i) {
    const double time = i * spec.dt_s;
    const double s = spec.s_of_t(time);
    const Pose p = centre_at(s, spec.closed);
    const double e = spec.e_of_s(s);
    t.columns[0].push_back(time);
    t.columns[1].push_back(p.x - e * std::sin(p.heading));
    t.columns[2].push_back(p.y + e * std::cos(p.heading));
    t.columns[3].push_back(p.heading + spec.heading_offset_rad);
  }
  return t;
}

// The test's own figures over the samples it put on the line in [lo, hi).
struct Expected {
  std::size_t samples = 0;
  double max_abs = 0, rmse = 0;
};
Expected expected(const LogSpec& spec, double lo, double hi) {
  Expected x;
  double int_sq = 0, time = 0, prev_t = 0, prev_e = 0;
  bool prev_in = false;
  for (int i = 0; i * spec.dt_s <= spec.t_end_s + 1e-9; ++i) {
    const double t = i * spec.dt_s;
    const double s = spec.s_of_t(t);
    const double s_lap = spec.closed ? std::fmod(s, kLap) : s;
    const bool in = s_lap >= lo && s_lap < hi && (spec.closed || (s >= 0 && s <= kLap));
    const double e = spec.e_of_s(s);
    if (in) {
      ++x.samples;
      x.max_abs = std::max(x.max_abs, std::abs(e));
      if (prev_in) int_sq += 0.5 * (prev_e * prev_e + e * e) * (t - prev_t), time += t - prev_t;
    }
    prev_in = in, prev_t = t, prev_e = e;
  }
  x.rmse = std::sqrt(int_sq / time);
  return x;
}

class RealLogs : public ::testing::Test {
 protected:
  test::TempDir dir;
  Track square(bool closed) {
    return load_track_file(dir.write(closed ? "loop.json" : "square.json", square_json(closed)));
  }
  RunMetrics analyze(const TelemetryTable& log, const Track& track, AnalysisOptions opt = {}) {
    return test::analyze_table(log, track, opt, "robot.csv");
  }
  const SegmentMetrics& segment(const RunMetrics& m, const std::string& name, int lap = -1) {
    for (const SegmentMetrics& s : m.primary.segments) {
      if (s.name == name && s.lap == lap) return s;
    }
    throw std::runtime_error("no segment " + name);
  }
};

TEST_F(RealLogs, RollingBackBehindTheStartIsLeftOutNotScoredAsLateralError) {
  LogSpec spec;
  // Back 60 mm in the first second, then forward at 150 mm/s to the end of the square.
  spec.s_of_t = [](double t) { return t < 1 ? -60 * t : -60 + 150 * (t - 1); };
  spec.t_end_s = 1 + (kLap + 60) / 150;
  spec.e_of_s = [](double s) { return s < 0 ? 3.0 : 3 * std::sin(s / 97); };
  const RunMetrics m = analyze(make_log(spec), square(false));
  EXPECT_EQ(m.status, RunStatus::completed) << m.status_reason;
  EXPECT_GT(m.outside.before_start, 80u);  // the rolling back and most of the return
  EXPECT_EQ(m.outside.after_end, 0u);
  const Expected side = expected(spec, 100, 500);
  EXPECT_NEAR(*segment(m, "side 1").stats.max_abs_mm, side.max_abs, 1e-6);
  EXPECT_NEAR(*segment(m, "side 1").stats.rmse_mm, side.rmse, 1e-6);
  // The whole run: never the 60 mm along the line behind the start.
  const Expected all = expected(spec, 0, kLap + 1);
  EXPECT_NEAR(*m.primary.overall.max_abs_mm, all.max_abs, 1e-6);
  EXPECT_LT(*m.primary.overall.max_abs_mm, 3.0 + 1e-9);
}

TEST_F(RealLogs, RunningOnPastTheEndIsLeftOut) {
  LogSpec spec;
  spec.s_of_t = [](double t) { return 150 * t; };
  spec.t_end_s = (kLap + 150) / 150;  // 150 mm on past the end
  const RunMetrics m = analyze(make_log(spec), square(false));
  EXPECT_EQ(m.status, RunStatus::completed);
  EXPECT_NEAR(static_cast<double>(m.outside.after_end), 100, 2);
  const Expected all = expected(spec, 0, kLap + 1);
  EXPECT_EQ(m.primary.overall.samples, all.samples);
  EXPECT_NEAR(*m.primary.overall.max_abs_mm, all.max_abs, 1e-6);
}

// Each segment's samples are exactly those whose place along their lap its region holds,
// however the robot wanders back and forth over the regions' edges, lap after lap (the
// metrics look a sample's sets up once per stretch between edges).
TEST_F(RealLogs, EverySegmentHoldsExactlyTheSamplesItsRegionHolds) {
  LogSpec spec;
  spec.closed = true;
  spec.dt_s = 0.005;
  spec.s_of_t = [](double t) { return 850 + 180 * t + 70 * std::sin(3 * t); };
  spec.t_end_s = 2.3 * kLap / 180;
  const Track track = square(true);
  const AlignedRun run = align_telemetry(make_log(spec), track, {}, "robot.csv");
  const RunMetrics m = compute_run_metrics(run, track, {});
  ASSERT_EQ(m.status, RunStatus::completed) << m.status_reason;
  const double L = track.length_mm;
  const auto held = [&](std::size_t i, const TrackRegion& r) {
    return run.place[i] == Placement::on_track && std::isfinite(run.e_mm[i]) &&
           region_holds(r, run.s_mm[i] - run.lap[i] * L, L);
  };
  std::size_t checked = 0;
  for (const SegmentMetrics& seg : m.primary.segments) {
    const TrackRegion& r = *std::find_if(track.regions.begin(), track.regions.end(),
                                         [&](const TrackRegion& x) { return x.name == seg.name; });
    std::size_t n = 0;
    for (std::size_t i = 0; i < run.t_s.size(); ++i) n += run.lap[i] == seg.lap && held(i, r);
    EXPECT_EQ(seg.stats.samples, n) << seg.name << " lap " << seg.lap;
    checked += n;
  }
  EXPECT_GT(checked, run.t_s.size() / 4) << "a third of each lap lies in a region";
  std::size_t straight = 0;
  for (std::size_t i = 0; i < run.t_s.size(); ++i) {
    straight += std::any_of(track.regions.begin(), track.regions.end(),
                            [&](const TrackRegion& r) { return r.kind == RegionKind::straight && held(i, r); });
  }
  EXPECT_EQ(m.primary.kind(RegionKind::straight).stats.samples, straight);
}

// A long pose log is aligned in chunks on two threads, each chunk after the first from a
// guess that the window carried in from the chunk before must meet: the result must be one
// pass's to the bit, also where a chunk starts in a gap, off the line, on a robot backing
// up, a lap on on a loop, or holds no pose at all.
TEST_F(RealLogs, ChunksAlignALongLogExactlyAsOnePass) {
  const auto same = [](const auto& a, const auto& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
  };
  struct Case {
    const char* name;
    bool closed;
    double laps;
  };
  for (const Case& k : {Case{"open", false, 1.0}, Case{"loop", true, 3.2}}) {
    LogSpec spec;
    spec.closed = k.closed;
    spec.dt_s = 0.0001;  // a quarter of a million samples and more
    const double v = 150;
    spec.t_end_s = k.laps * kLap / v;
    spec.s_of_t = [v](double t) { return v * t - 25 * std::sin(2 * t) * std::sin(2 * t); };  // backs up now and then
    TelemetryTable log = make_log(spec);
    const std::size_t n = log.rows();
    ASSERT_GT(n, 200000u);
    AlignOptions chunked = {}, one = {};
    chunked.chunk_samples = 20000;
    one.chunk_samples = 0;
    // Where the chunks begin (align.cpp: chunk j of n / chunk_samples starts at j n / chunks):
    // at each, a gap, then a stretch far off the line; one chunk without any pose at all.
    const std::size_t chunks = n / chunked.chunk_samples;
    for (std::size_t c = 1; c < chunks; ++c) {
      const std::size_t at = c * n / chunks;
      for (std::size_t i = at; i < at + 40; ++i) log.columns[1][i] = log.columns[2][i] = NAN;
      for (std::size_t i = at + 40; i < at + 900; ++i) log.columns[1][i] += 400;
    }
    const std::size_t blank = 5 * n / chunks;
    for (std::size_t i = blank - 100; i < 6 * n / chunks + 100; ++i) log.columns[1][i] = log.columns[2][i] = NAN;
    const Track track = square(k.closed);
    const AlignedRun a = align_telemetry(log, track, chunked, "robot.csv");
    const AlignedRun b = align_telemetry(log, track, one, "robot.csv");
    EXPECT_TRUE(same(a.place, b.place)) << k.name;
    EXPECT_TRUE(same(a.s_mm, b.s_mm)) << k.name;
    EXPECT_TRUE(same(a.lap, b.lap)) << k.name;
    EXPECT_TRUE(same(a.e_mm, b.e_mm)) << k.name;
    EXPECT_TRUE(same(a.heading_err_rad, b.heading_err_rad)) << k.name;
    EXPECT_TRUE(same(a.pose_mm, b.pose_mm)) << k.name;
    EXPECT_TRUE(same(a.t_s, b.t_s)) << k.name;
    // Without the projected points (analyze drawing no figure): the same alignment.
    AlignOptions no_points = chunked;
    no_points.keep_pose = false;
    const AlignedRun c = align_telemetry(log, track, no_points, "robot.csv");
    EXPECT_TRUE(c.pose_mm.empty()) << k.name;
    EXPECT_EQ(a.pose_mm.size(), n) << k.name;
    EXPECT_TRUE(same(a.s_mm, c.s_mm) && same(a.e_mm, c.e_mm) && same(a.place, c.place)) << k.name;
    EXPECT_EQ(a.outside.off_line, b.outside.off_line) << k.name;
    EXPECT_EQ(a.outside.no_position, b.outside.no_position) << k.name;
    EXPECT_EQ(a.outside.too_fast, b.outside.too_fast) << k.name;
    // Along the line (sides 1 and 3) an excursion is a jump no robot makes in 0.1 ms; across it, off the line.
    EXPECT_GT(b.outside.off_line + b.outside.too_fast, 500 * (chunks - 1))
        << k.name << ": the excursions are left out " << b.outside.off_line << " " << b.outside.too_fast;
    // And it was worth it: each guess (in the right lap on the loop) met the carried window
    // just past its excursion; only the chunk without a pose was redone whole.
    EXPECT_EQ(b.redone_samples, 0u);
    EXPECT_GT(a.redone_samples, n / chunks) << k.name << ": the blank chunk";
    EXPECT_LT(a.redone_samples, n / chunks + 1500 * chunks) << k.name;
    if (k.closed) {
      EXPECT_EQ(b.lap.back(), 3) << "four laps started";
    }
  }
}

TEST_F(RealLogs, ALoopStartedMidwayAndDrivenTwoAndAHalfLapsScoresEachLap) {
  LogSpec spec;
  spec.closed = true;
  const double s0 = 1000;
  spec.s_of_t = [s0](double t) { return s0 + 200 * t; };
  spec.t_end_s = 2.5 * kLap / 200;
  // A larger error on lap 2, so that the laps differ.
  spec.e_of_s = [](double s) { return (std::floor(s / kLap) == 2 ? 5 : 2) * std::sin(s / 61); };
  const Track loop = square(true);
  ASSERT_TRUE(loop.closed);
  const RunMetrics m = analyze(make_log(spec), loop);
  EXPECT_EQ(m.status, RunStatus::completed) << m.status_reason;
  EXPECT_NEAR(m.distance_mm, 2.5 * kLap, 2.0 + 1e-9);  // to within the last sample's 2 mm
  // From s = 1000 on: the rest of lap 0, all of lap 1, lap 2 up to s = 2828 of it.
  ASSERT_EQ(m.primary.laps.size(), 3u);
  EXPECT_EQ(m.laps_completed, 1);
  EXPECT_FALSE(m.primary.laps[0].complete);
  EXPECT_TRUE(m.primary.laps[1].complete);
  EXPECT_FALSE(m.primary.laps[2].complete);
  EXPECT_NEAR(m.primary.laps[1].t_end_s - m.primary.laps[1].t_start_s, kLap / 200,
              0.021);  // first to last sample: up to a step short at each end
  // Lap 2's own figures, by the test's arithmetic over its samples.
  const auto in_lap2 = [](double s) { return s >= 2 * kLap && s < 3 * kLap; };
  double mx = 0;
  for (int i = 0; i * spec.dt_s <= spec.t_end_s + 1e-9; ++i) {
    const double s = spec.s_of_t(i * spec.dt_s);
    if (in_lap2(s)) mx = std::max(mx, std::abs(spec.e_of_s(s)));
  }
  EXPECT_NEAR(*m.primary.laps[2].stats.max_abs_mm, mx, 1e-6);
  EXPECT_GT(*m.primary.laps[2].stats.rmse_mm, 2 * *m.primary.laps[1].stats.rmse_mm);
  // Regions repeat lap by lap: side 1 of lap 1 and lap 2.
  EXPECT_GT(segment(m, "side 1", 1).stats.samples, 100u);
  EXPECT_GT(*segment(m, "side 1", 2).stats.max_abs_mm, 4.0);
  EXPECT_LT(*segment(m, "side 1", 1).stats.max_abs_mm, 2.0 + 1e-9);
  EXPECT_EQ(segment(m, "side 1", 0).stats.samples, 0u) << "lap 0 started past side 1";
}

// analyze parses only the columns the alignment will use: the axle's pose is skipped where
// the sensor's is in the header. A sensor column with no value at all must still fall back
// to the axle, exactly as the alignment of the whole table does.
TEST_F(RealLogs, AFileWithEmptySensorColumnsIsScoredOnTheAxlesPoseAsTheWholeTableIs) {
  LogSpec spec;
  spec.s_of_t = [](double t) { return 150 * t; };
  spec.t_end_s = kLap / 150;
  const TelemetryTable mm = make_log(spec);
  const Track track = square(false);
  const auto write = [&](const char* name, bool sensor_values) {
    std::string csv = "t_s,x_mm,y_mm,sx_mm,sy_mm,pitch_true_deg,pitch_deg\n";
    for (std::size_t i = 0; i < mm.rows(); ++i) {
      const double x = mm.columns[1][i], y = mm.columns[2][i];
      csv += sensor_values ? format("%.17g,0,0,%.17g,%.17g,0.25,0.5\n", mm.columns[0][i], x, y)
                           : format("%.17g,%.17g,%.17g,,,,0.5\n", mm.columns[0][i], x, y);
    }
    return dir.write(name, csv);
  };
  for (const bool sensor_values : {true, false}) {
    const std::string file = write(sensor_values ? "sensor.csv" : "axle.csv", sensor_values);
    const AnalysedRun b = test::analyze_file(file, track, {});
    const RunMetrics whole = test::analyze_table(read_telemetry_csv(file), track, {}, file);
    EXPECT_EQ(b.metrics.samples_scored, whole.samples_scored) << file;
    EXPECT_GT(b.metrics.samples_scored, mm.rows() / 2) << file << ": scored on the pose that has values";
    EXPECT_DOUBLE_EQ(*b.metrics.primary.overall.rmse_mm, *whole.primary.overall.rmse_mm) << file;
    // With values the true pitch is preferred; an empty one falls back on the estimate.
    EXPECT_EQ(b.metrics.pitch_source, sensor_values ? "pitch_true_deg" : "pitch_deg") << file;
    EXPECT_EQ(b.metrics.pitch_source, whole.pitch_source) << file;
  }
}

TEST_F(RealLogs, MetresDegreesAndMillisecondsGiveTheSameNumbersAsTheContractsUnits) {
  LogSpec spec;
  spec.s_of_t = [](double t) { return 150 * t; };
  spec.t_end_s = kLap / 150;
  spec.heading_offset_rad = deg_to_rad(2);
  const TelemetryTable mm = make_log(spec);
  std::string csv = "time_ms,x_m,y_m,heading_deg\n";
  for (std::size_t i = 0; i < mm.rows(); ++i) {
    csv += format("%.17g,%.17g,%.17g,%.17g\n", mm.columns[0][i] * 1000, mm.columns[1][i] / 1000,
                  mm.columns[2][i] / 1000, rad_to_deg(mm.columns[3][i]));
  }
  const std::string file = dir.write("robot.csv", csv);
  AnalysisOptions opt;
  opt.renames = {{"t_ms", "time_ms"}, {"sx_m", "x_m"}, {"sy_m", "y_m"}};
  const Track track = square(false);
  const RunMetrics a = analyze(mm, track);
  const RunMetrics b = test::analyze_file(file, track, opt).metrics;
  EXPECT_NEAR(*b.primary.overall.rmse_mm, *a.primary.overall.rmse_mm, 1e-9);
  EXPECT_NEAR(*b.primary.overall.max_abs_mm, *a.primary.overall.max_abs_mm, 1e-9);
  EXPECT_NEAR(b.duration_s.value(), a.duration_s.value(), 1e-9);
  ASSERT_TRUE(b.heading.has_value());
  EXPECT_NEAR(*b.heading->rms_deg, 2.0, 1e-6) << "the heading's 2 degree offset";
  // Metres left in x_mm: refused, with the reason and what to do.
  const TelemetryTable metres = [&] {
    TelemetryTable t = mm;
    for (double& v : t.columns[1]) v /= 1000;
    for (double& v : t.columns[2]) v /= 1000;
    return t;
  }();
  try {
    analyze(metres, track);
    FAIL() << "a pose in metres was scored";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is it in metres? name the columns x_m, y_m"), std::string::npos) << e.what();
  }
}

TEST_F(RealLogs, AnEstimateLoggedAtAThirdOfThePoseRateIsScoredOnItsOwnSamples) {
  LogSpec spec;
  spec.s_of_t = [](double t) { return 150 * t; };
  spec.t_end_s = kLap / 150;
  TelemetryTable log = make_log(spec);
  const int est = log.add_column("e_est_mm");
  for (std::size_t i = 0; i < log.rows(); ++i) log.columns[est][i] = i % 3 == 0 ? 1.25 : NAN;
  AnalysisOptions opt;
  opt.align.channel = ErrorChannel::estimated;
  const RunMetrics m = analyze(log, square(false), opt);
  EXPECT_EQ(m.primary.channel, Channel::estimated);
  EXPECT_NEAR(static_cast<double>(m.primary.overall.samples), static_cast<double>(log.rows()) / 3.0, 1.0);
  EXPECT_NEAR(*m.primary.overall.rmse_mm, 1.25, 1e-9) << "a constant error's RMSE is that error";
  EXPECT_NEAR(m.primary.overall.span, m.duration_s.value(), 0.05) << "the intervals span the gaps";
  ASSERT_TRUE(m.other.has_value());
  EXPECT_EQ(m.other->overall.samples, log.rows()) << "the pose's channel keeps every sample";
}

TEST_F(RealLogs, APolylineReferenceAndATrackFromACsvOfPoints) {
  // A gentle S through 41 points; the log 2 mm to the left of it, mid-segment.
  std::vector<std::pair<double, double>> pts;
  for (int i = 0; i <= 40; ++i) pts.push_back({i * 50.0, 150 * std::sin(i * 50.0 / 400)});
  std::string json = R"({"name": "s", "pieces": [{"kind": "polyline", "points_mm": [)";
  std::string csv = "x_m,y_m\n";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    json += format("%s[%g, %.17g]", i ? ", " : "", pts[i].first, pts[i].second);
    csv += format("%.17g,%.17g\n", pts[i].first / 1000, pts[i].second / 1000);
  }
  json += "]}]}";
  for (const Track& track : {load_track_file(dir.write("s.json", json)), load_track_file(dir.write("s.csv", csv))}) {
    TelemetryTable log;
    for (const char* c : {"t_s", "x_mm", "y_mm"}) log.add_column(c);
    double t = 0;
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      const double dx = pts[k + 1].first - pts[k].first, dy = pts[k + 1].second - pts[k].second,
                   len = std::hypot(dx, dy);
      for (double f : {0.25, 0.5, 0.75}) {
        log.columns[0].push_back(t += 0.1);
        log.columns[1].push_back(pts[k].first + f * dx - 2 * dy / len);
        log.columns[2].push_back(pts[k].second + f * dy + 2 * dx / len);
      }
    }
    const RunMetrics m = analyze(log, track);
    EXPECT_NEAR(*m.primary.overall.max_abs_mm, 2.0, 1e-6) << track.name;
    EXPECT_NEAR(*m.primary.overall.mean_signed_mm, 2.0, 1e-6) << "left of the line is positive";
  }
}

TEST_F(RealLogs, EachRefusalSaysWhyAndWhatToDo) {
  const Track track = square(false);
  LogSpec spec;
  spec.s_of_t = [](double t) { return 150 * t; };
  spec.t_end_s = 10;
  auto refusal = [&](const TelemetryTable& log, AnalysisOptions opt = {}) {
    try {
      analyze(log, track, opt);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  // Started 180 mm from the track's start: refused with the distance; a wider gate takes it.
  TelemetryTable shifted = make_log(spec);
  for (double& y : shifted.columns[2]) y += 180;
  EXPECT_NE(refusal(shifted).find("robot.csv: the log starts 180 mm from the start of track 'square' (at most 100: "
                                  "`start_distance_mm`)"),
            std::string::npos)
      << refusal(shifted);
  // Started a little off (30 mm to the side, 20 behind): accepted.
  TelemetryTable near = make_log(spec);
  for (double& y : near.columns[2]) y += 30;
  for (double& x : near.columns[1]) x -= 20;
  EXPECT_EQ(refusal(near), "(accepted)");
  // A clock in milliseconds under t_s.
  TelemetryTable ms = make_log(spec);
  for (double& t : ms.columns[0]) t *= 1000;
  EXPECT_NE(refusal(ms).find("is the clock in milliseconds? name the column t_ms"), std::string::npos);
  // Odometry with a placeholder error column: no data, no score.
  TelemetryTable odo;
  for (const char* c : {"t_s", "s_odom_mm", "e_true_mm"}) odo.add_column(c);
  for (int i = 0; i < 100; ++i)
    odo.columns[0].push_back(i * 0.01), odo.columns[1].push_back(i * 1.5), odo.columns[2].push_back(0);
  EXPECT_NE(refusal(odo).find("e_true_mm is 0 in every sample on the track: a placeholder"), std::string::npos);
  // A loop that does not close.
  EXPECT_NE(
      [&] {
        try {
          track_from_json(nlohmann::json::parse(R"({"start": {"x_mm": 0, "y_mm": 0}, "closed": true,
          "pieces": [{"kind": "straight", "length_mm": 500}]})"),
                          "open.json");
        } catch (const InputError& e) {
          return std::string(e.what());
        }
        return std::string();
      }()
          .find("open.json: /closed: the layout ends 500.0 mm from its start and 0.00 degrees off its heading"),
      std::string::npos);
}

TEST_F(RealLogs, ASampleOnABoundaryBelongsToOneRegionAndTheLogCanBeTrimmed) {
  // 128 mm/s sampled at 128 Hz: a sample on every whole millimetre, exactly.
  LogSpec spec;
  spec.dt_s = 1.0 / 128;
  spec.s_of_t = [](double t) { return 128 * t; };
  spec.t_end_s = kLap / 128;
  const Track track = square(false);
  const RunMetrics m = analyze(make_log(spec), track);
  // side 1 is [100, 500): s = 100 ... 499; 500 opens corner 1's neighbour, not side 1.
  EXPECT_EQ(segment(m, "side 1").stats.samples, 400u);
  // Trimmed to t = 2 ... 4 s: s = 256 ... 512, judged as the part of a run it is.
  AnalysisOptions trim;
  trim.align.t_start_s = 2.0;
  trim.align.t_end_s = 4.0;
  trim.metrics.completion_tolerance_mm = kLap;
  const RunMetrics part = analyze(make_log(spec), track, trim);
  EXPECT_EQ(part.primary.overall.samples, 257u);
  EXPECT_EQ(segment(part, "side 1").stats.samples, 244u);
  EXPECT_EQ(part.samples_total, m.samples_total);
}

TEST_F(RealLogs, DeviationCsvHasOneRowPerScoredSampleWithItsLapAndRegion) {
  LogSpec spec;
  spec.closed = true;
  spec.s_of_t = [](double t) { return 200 * t; };
  spec.t_end_s = 1.5 * kLap / 200;
  const Track loop = square(true);
  const AlignedRun a = align_telemetry(make_log(spec), loop, {}, "robot.csv");
  const std::string csv = deviation_csv(a, loop);
  EXPECT_EQ(csv.rfind("t_s,lap,s_mm,e_mm,heading_err_rad,region\n", 0), 0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), a.t_s.size() + 1);
  EXPECT_NE(csv.find(",1,"), std::string::npos) << "lap 1 is there";
  EXPECT_NE(csv.find(",side 1\n"), std::string::npos);
  EXPECT_NE(csv.find(",corner 1\n"), std::string::npos);
}

// A long run's deviation.csv is formatted in chunks by both cores and written in order:
// the file must be the one pass's text byte for byte, whatever the chunks' boundaries
// (here the last chunk is a part one) and with samples off the line between them.
TEST_F(RealLogs, ALongDeviationCsvWrittenInChunksIsTheOnePassText) {
  LogSpec spec;
  spec.closed = true;
  spec.dt_s = 0.0002;
  spec.s_of_t = [](double t) { return 200 * t; };
  spec.t_end_s = 1.3 * kLap / 200;  // ~24,000 rows a lap: chunks of 16,384 end mid-lap
  TelemetryTable log = make_log(spec);
  for (std::size_t i = 30000; i < 30500; ++i) log.columns[1][i] += 400;  // off the line, left out
  const Track loop = square(true);
  const AlignedRun a = align_telemetry(log, loop, {}, "robot.csv");
  ASSERT_GT(a.t_s.size(), 100000u) << "long enough for the chunked writer";
  const std::string file = dir.file("deviation.csv");
  write_deviation_csv(file, a, loop);
  const std::string written = test::slurp(file);
  const std::string one_pass = deviation_csv(a, loop);
  EXPECT_EQ(written.size(), one_pass.size());
  EXPECT_TRUE(written == one_pass);
  EXPECT_EQ(static_cast<std::size_t>(std::count(written.begin(), written.end(), '\n')),
            a.t_s.size() + 1 - a.outside.off_line);
}

}  // namespace
}  // namespace magnav
