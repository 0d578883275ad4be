// Laps at any sample spacing, with or without a clock: a loop driven twice is two laps
// whether its samples lie 1 mm, 50 mm or 5 m apart, and a lap's ends are where the run
// crossed the start line, not wherever a sample happens to lie near it.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "analysis/report.hpp"
#include "core/track_json.hpp"
#include "tests/support/analysis_calls.hpp"

namespace magnav {
namespace {

constexpr double kPi = 3.14159265358979323846;

double speed_mm_s(double step_mm) { return 100.0 * step_mm; }

// A circle of radius r, as a JSON track: its own geometry, written here.
Track circle(double r_mm) {
  const nlohmann::json doc = {
      {"name", "circle"},
      {"closed", true},
      {"start", {{"x_mm", 0.0}, {"y_mm", 0.0}, {"heading_deg", 0.0}}},
      {"line_width_mm", 15.0},
      {"pieces", {{{"kind", "arc"}, {"direction", "left"}, {"angle_deg", 360}, {"length_mm", 2 * kPi * r_mm}}}}};
  return track_from_json(doc, "circle.json", SegmentRule{});
}

// Points on the circle (centred where a left-turning track from the origin heading +x puts
// it: (0, r)) from arc length s0 to s1, every `step` mm; with a 100 Hz clock or none.
TelemetryTable drive(double r_mm, double s0, double s1, double step, bool clock) {
  TelemetryTable t;
  const int ts = clock ? t.add_column("t_s") : -1;
  const int x = t.add_column("x_mm"), y = t.add_column("y_mm");
  for (double s = s0; s <= s1 + 1e-9; s += step) {
    const double a = s / r_mm;
    if (clock) t.columns[static_cast<std::size_t>(ts)].push_back(s / speed_mm_s(step));
    t.columns[static_cast<std::size_t>(x)].push_back(r_mm * std::sin(a));
    t.columns[static_cast<std::size_t>(y)].push_back(r_mm - r_mm * std::cos(a));
  }
  return t;
}

struct Case {
  double step_mm;
  bool clock;
};

TEST(Laps, ALoopDrivenTwiceIsTwoLapsAtAnySpacing) {
  const double r = 100000.0;  // 100 m: a lap of 628 m, sampled every 5 m or every 1 mm
  const Track track = circle(r);
  const double L = track.length_mm;
  std::mt19937 rng(47);
  for (const Case c : {Case{1.0, true}, Case{1.0, false}, Case{50.0, true}, Case{50.0, false}, Case{5000.0, true},
                       Case{5000.0, false}}) {
    SCOPED_TRACE("every " + std::to_string(c.step_mm) + " mm, " + (c.clock ? "with" : "without") + " a clock");
    AnalysisOptions o;  // a top speed the run's own (a car's, at 5 m a sample)
    o.align.max_speed_mm_s = 2 * speed_mm_s(c.step_mm);
    // From the line, round twice and a little on: two whole laps and the third begun.
    const RunMetrics from_line =
        test::analyze_table(drive(r, 0.0, 2 * L + 3 * c.step_mm, c.step_mm, c.clock), track, o, "run.csv");
    EXPECT_EQ(from_line.laps_completed, 2);
    ASSERT_GE(from_line.primary.laps.size(), 2u);
    EXPECT_TRUE(from_line.primary.laps[0].complete);
    EXPECT_TRUE(from_line.primary.laps[1].complete);
    if (c.clock) {
      // The lap's ends are where the line was crossed (2 L at the run's speed), not the
      // samples either side of it.
      const double v = speed_mm_s(c.step_mm);
      EXPECT_NEAR(from_line.primary.laps[1].t_end_s, 2 * L / v, 1e-6);
      EXPECT_NEAR(from_line.primary.laps[1].t_start_s, L / v, 1e-6);
    } else {
      EXPECT_TRUE(std::isnan(from_line.primary.laps[1].t_end_s));
    }
    // From a random point partway round to another: only the lap between two crossings is whole.
    std::uniform_real_distribution<double> partway(0.2 * L, 0.8 * L);
    const double s0 = partway(rng), s1 = 2 * L + partway(rng);
    const RunMetrics midway = test::analyze_table(drive(r, s0, s1, c.step_mm, c.clock), track, o, "run.csv");
    EXPECT_EQ(midway.laps_completed, 1);
    ASSERT_EQ(midway.primary.laps.size(), 3u);
    EXPECT_FALSE(midway.primary.laps[0].complete);
    EXPECT_TRUE(midway.primary.laps[1].complete);
    EXPECT_FALSE(midway.primary.laps[2].complete);
    const ResultsTable table = build_results_table({midway}, {"run"}, track);
    EXPECT_NE(table_to_markdown(table).find("Completed (1 lap, "), std::string::npos) << table_to_markdown(table);
  }
}

}  // namespace
}  // namespace magnav
