// A course at a circuit's scale, as the TUMFTM racetrack database publishes one: a centre
// line every 5 m in metres under a '#' header with the track's widths, not closed, and a
// raceline driven twice with no clock. Declared a loop of its width, it is two laps, and
// every scored sample equals a brute-force closest point written here.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "analysis/report.hpp"
#include "core/track_file.hpp"
#include "tests/support/analysis_calls.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

constexpr double kPi = 3.14159265358979323846;

// An oval of 400 m by 150 m half-axes with a wobble (curves of several radii), every
// ~5 m from parameter `from` on, offset `inside_m` towards its centre: points in metres.
std::vector<Vec2> oval_m(double inside_m, double from, double turns, double step_m) {
  const auto at = [](double t) { return Vec2{400.0 * std::cos(t) + 30.0 * std::cos(3 * t), 150.0 * std::sin(t)}; };
  std::vector<Vec2> pts;
  for (double t = from; t <= from + 2 * kPi * turns;) {
    const Vec2 p = at(t), q = at(t + 1e-6);
    const Vec2 d = {(q.x_mm - p.x_mm) / 1e-6, (q.y_mm - p.y_mm) / 1e-6};
    const double speed = std::hypot(d.x_mm, d.y_mm);
    // Counter-clockwise: the inside is to the left of the direction of travel.
    pts.push_back({p.x_mm - d.y_mm / speed * inside_m, p.y_mm + d.x_mm / speed * inside_m});
    t += step_m / speed;
  }
  return pts;
}

// The closest point of a closed polyline (points in mm) to q, by every segment: the
// distance and the arc length there.
std::pair<double, double> brute_closest(const std::vector<Vec2>& line, Vec2 q) {
  double best = std::numeric_limits<double>::infinity(), best_s = 0.0, s = 0.0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Vec2 a = line[i], b = line[(i + 1) % line.size()];
    const double dx = b.x_mm - a.x_mm, dy = b.y_mm - a.y_mm, len = std::hypot(dx, dy);
    double f = ((q.x_mm - a.x_mm) * dx + (q.y_mm - a.y_mm) * dy) / (len * len);
    f = std::clamp(f, 0.0, 1.0);
    const double d = std::hypot(a.x_mm + f * dx - q.x_mm, a.y_mm + f * dy - q.y_mm);
    if (d < best) best = d, best_s = s + f * len;
    s += len;
  }
  return {best, best_s};
}

// Every sample of `run` on the track equals the brute-force closest point of the closed
// polyline `centre_m` to the pose `driven_m[k]` (both in metres): its distance, and its s
// on the lap. Returns how many samples were on the track.
std::size_t expect_brute_force_projection(const AnalysedRun& run, const Track& track, const std::vector<Vec2>& centre_m,
                                          const std::vector<Vec2>& driven_m) {
  std::vector<Vec2> centre_mm;
  for (const Vec2& p : centre_m) centre_mm.push_back({p.x_mm * 1000.0, p.y_mm * 1000.0});
  std::size_t scored = 0;
  for (std::size_t k = 0; k < run.aligned.s_mm.size(); ++k) {
    if (run.aligned.place[k] != Placement::on_track) continue;
    const auto [d, s] = brute_closest(centre_mm, {driven_m[k].x_mm * 1000.0, driven_m[k].y_mm * 1000.0});
    EXPECT_NEAR(std::abs(run.aligned.e_mm[k]), d, 1e-6 * d + 1e-6) << "sample " << k;
    EXPECT_LT(std::abs(std::remainder(run.aligned.s_mm[k] - s, track.length_mm)), 1e-3) << "sample " << k;
    ++scored;
  }
  return scored;
}

TEST(CourseScale, ACircuitInMetresDeclaredALoopOfItsWidthIsTwoLaps) {
  const test::TempDir scratch_dir;  // a fresh folder of this process's own
  const std::filesystem::path dir = scratch_dir.path();
  std::filesystem::create_directories(dir);
  const std::vector<Vec2> centre = oval_m(0.0, 0.0, 1.0 - 1e-3, 5.0);  // stops short of its start: not closed
  {
    std::ofstream f(dir / "Oval.csv");
    f.precision(17);
    f << "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
    for (const Vec2& p : centre) f << p.x_mm << "," << p.y_mm << ",6.0,6.0\n";
  }
  // 3.3 m inside, from 20 m before the start line round twice to 20 m past it.
  const std::vector<Vec2> raceline = oval_m(3.3, -0.05, 2.0 + 0.1 / (2 * kPi), 5.0);
  {
    std::ofstream f(dir / "Oval-raceline.csv");
    f.precision(17);
    f << "# x_m,y_m\n";
    for (const Vec2& p : raceline) f << p.x_mm << "," << p.y_mm << "\n";
  }
  CourseOptions course;
  course.closed = true;
  course.line_width_mm = 12000.0;
  const Track track = load_track_file((dir / "Oval.csv").string(), {}, course);
  ASSERT_TRUE(track.closed);
  EXPECT_GT(track.segment_rule->window_mm, 14000.0);  // three spacings of 5 m, not 100 mm
  const AnalysedRun run = test::analyze_file((dir / "Oval-raceline.csv").string(), track, {});
  EXPECT_EQ(run.metrics.laps_completed, 2);
  const std::string table = table_to_markdown(build_results_table({run.metrics}, {"raceline"}, track));
  EXPECT_NE(table.find("2 laps"), std::string::npos) << table;

  EXPECT_EQ(expect_brute_force_projection(run, track, centre, raceline), raceline.size());
}

// Monza as the TUMFTM racetrack database published it (tests/fixtures/tumftm, at commit
// 1764427 of github.com/TUMFTM/racetrack-database): its centre line every 5 m under a
// '# x_m,y_m' header, not closed, and the minimum-curvature raceline, driven twice with no
// clock (the raceline's rows twice, then its first row again: two whole loops back to the
// start line). Declared a loop 12 m wide: two laps, Table I says so, every scored sample
// equals a brute-force closest point of the published centre line, and the segments are the
// circuit's own corners and curves (its lengths scaled to a 12 m road: segment_rule).
TEST(CourseScale, TheTumftmMonzaFilesAsPublishedAreTwoLapsProjectedExactly) {
  const std::string dir = std::string(MAGNAV_SOURCE_DIR) + "/tests/fixtures/tumftm/";
  const auto points_m = [](const std::string& path) {
    std::ifstream f(path);
    std::string line;
    std::vector<Vec2> pts;
    while (std::getline(f, line)) {
      if (line.empty() || line[0] == '#') continue;
      const std::size_t comma = line.find(',');
      pts.push_back({std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1))});
    }
    return pts;
  };
  const std::vector<Vec2> centre = points_m(dir + "Monza_centerline.csv");
  const std::vector<Vec2> raceline = points_m(dir + "Monza_raceline.csv");
  ASSERT_GT(std::hypot(centre.back().x_mm - centre.front().x_mm, centre.back().y_mm - centre.front().y_mm), 4.0)
      << "as published: the last point is not back at the first";
  const test::TempDir scratch_tmp;  // a fresh folder of this process's own
  const std::filesystem::path tmp = scratch_tmp.path();
  std::filesystem::create_directories(tmp);
  std::vector<Vec2> driven = raceline;
  driven.insert(driven.end(), raceline.begin(), raceline.end());
  driven.push_back(raceline.front());
  {
    std::ofstream f(tmp / "monza-twice.csv");
    f << "# x_m,y_m\n";
    f.precision(17);
    for (const Vec2& p : driven) f << p.x_mm << "," << p.y_mm << "\n";
  }
  CourseOptions course;
  course.closed = true;
  course.line_width_mm = 12000.0;
  const Track track = load_track_file(dir + "Monza_centerline.csv", {}, course);
  ASSERT_TRUE(track.closed);
  EXPECT_EQ(track.segment_rule->straight_radius_mm, 2000.0 * 12000.0 / 15.0);
  std::size_t corners = 0, curves = 0;
  for (const TrackRegion& r : track.regions)
    corners += r.kind == RegionKind::corner, curves += r.kind == RegionKind::curve;
  EXPECT_GE(corners, 4u) << "the chicanes";
  EXPECT_GE(curves, 3u) << "Curva Grande, Lesmo, Parabolica";
  const AnalysedRun run = test::analyze_file((tmp / "monza-twice.csv").string(), track, {});
  EXPECT_EQ(run.metrics.laps_completed, 2);
  const std::string table = table_to_markdown(build_results_table({run.metrics}, {"raceline"}, track));
  EXPECT_NE(table.find("2 laps"), std::string::npos) << table;
  RunMetrics one = run.metrics;
  one.laps_completed = 1;
  const std::string singular = table_to_markdown(build_results_table({one}, {"raceline"}, track));
  EXPECT_NE(singular.find("Completed (1 lap, "), std::string::npos) << singular;

  EXPECT_EQ(expect_brute_force_projection(run, track, centre, driven), driven.size());
}

}  // namespace
}  // namespace magnav
