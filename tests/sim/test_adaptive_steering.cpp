// The speed step and the speed-scheduled steering gain, run closed loop: the robot changes
// speed where it is told to, and the firmware's kp follows the speed it measures, within
// its bounds; with fixed gains kp never moves.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "tests/support/test_support.hpp"

namespace magnav::sim {
namespace {

// The paper's magnetic run, its cruise speed changed to `to_mm_s` once the odometry reads
// `at_mm` (the test's own 900 mm and 220 mm/s), its steering schedule as given.
RunResult stepped_run(const std::string& schedule, double at_mm = 900.0, double to_mm_s = 220.0) {
  ScenarioSpec sc = load_scenario_spec_file(test::source_path("scenarios/paper-magnetic.json"));
  const auto set = [&](const std::string& path, const nlohmann::json& v) {
    set_scenario_value(sc, path, v, {"test", path});
  };
  set("robot.firmware.balance.cruise_step_at_mm", at_mm);
  set("robot.firmware.balance.cruise_step_speed_mm_s", to_mm_s);
  set("robot.firmware.steering.schedule", schedule);
  set("robot.firmware.steering.schedule_speed_mm_s", sc.robot.firmware.balance.cruise_speed_mm_s);
  return run_scenario(compile_scenario(sc));
}

// The mean speed (mm/s) over the rows whose odometry lies in [from_mm, to_mm), and the
// mean kp there.
struct Stretch {
  double speed_mm_s = 0, kp = 0;
};
Stretch stretch(const RunResult& r, double from_mm, double to_mm) {
  const auto& t = *r.telemetry.column("t_s");
  const auto& s = *r.telemetry.column("s_odom_mm");
  std::size_t first = SIZE_MAX, last = 0;
  double kp = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] < from_mm || s[i] >= to_mm) continue;
    first = std::min(first, i), last = i;
    kp += r.steering_kp[i];
  }
  EXPECT_LT(first, last) << "the run reached " << to_mm << " mm";
  if (first >= last) return {};
  return {(s[last] - s[first]) / (t[last] - t[first]), kp / static_cast<double>(last - first + 1)};
}

TEST(AdaptiveSteering, TheCruiseSpeedStepsWhereTheOdometrySaysAndTheScheduledGainFollowsIt) {
  const RunResult fixed = stepped_run("fixed"), scheduled = stepped_run("speed");
  const auto& fw = load_scenario_file(test::source_path("scenarios/paper-magnetic.json")).spec.robot.firmware;
  const double cruise = fw.balance.cruise_speed_mm_s;
  const float kp_set = fw.steering.kp_mm_s_per_mm, lo_bound = fw.steering.speed_scale_min,
              hi_bound = fw.steering.speed_scale_max;
  for (const RunResult* r : {&fixed, &scheduled}) {
    ASSERT_EQ(r->steering_kp.size(), r->telemetry.rows()) << "one kp a telemetry row";
    // Before the step near the paper's cruise speed, well after it near the new one (the
    // ramp to 220 mm/s takes well under 300 mm).
    const Stretch before = stretch(*r, 300.0, 850.0), after = stretch(*r, 1200.0, 2400.0);
    EXPECT_NEAR(before.speed_mm_s, cruise, 15.0);
    EXPECT_NEAR(after.speed_mm_s, 220.0, 20.0);
  }
  const auto [lo, hi] = std::minmax_element(fixed.steering_kp.begin(), fixed.steering_kp.end());
  EXPECT_FLOAT_EQ(*lo, *hi) << "fixed gains do not move";
  EXPECT_FLOAT_EQ(*lo, kp_set);
  // Scheduled: kp / kp_set tracks speed / reference speed, stretch by stretch.
  for (const auto& [from, to] : {std::pair{300.0, 850.0}, std::pair{1200.0, 2400.0}}) {
    const Stretch st = stretch(scheduled, from, to);
    EXPECT_NEAR(st.kp / kp_set, st.speed_mm_s / cruise, 0.08) << from << "-" << to << " mm";
  }
  // Held within its bounds at every row: standing at the start, at the top of the ramp.
  const auto [slo, shi] = std::minmax_element(scheduled.steering_kp.begin(), scheduled.steering_kp.end());
  EXPECT_GE(*slo, lo_bound * kp_set - 1e-3f);
  EXPECT_LE(*shi, hi_bound * kp_set + 1e-3f);
  EXPECT_FLOAT_EQ(*slo, lo_bound * kp_set) << "the lower bound is reached while the robot stands";
}

}  // namespace
}  // namespace magnav::sim
