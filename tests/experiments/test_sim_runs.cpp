// End-to-end: the paper's scenarios through the simulator, the firmware inside it, and
// the analysis. The bands are the paper's numbers where the model reaches them; see the
// notes on issue 5 for those it does not reach yet.
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/telemetry.hpp"
#include "experiments/scoring.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

struct Outcome {
  sim::RunResult run;
  RunMetrics metrics;
};

// Scenario fields to set before the run, by path.
using Edits = std::vector<std::pair<std::string, nlohmann::json>>;

Outcome simulate(const std::string& scenario, const Edits& edits = {}) {
  sim::Scenario sc = sim::load_scenario_file(test::source_path("scenarios/" + scenario));
  for (const auto& [path, value] : edits) sim::set_scenario_value(sc, path, value, {"test", path});
  sim::finalize_scenario(sc);
  Outcome o;
  o.run = sim::run_scenario(sc);
  o.metrics = experiments::score_run(o.run, sc).metrics;
  return o;
}

// The median over a handful of seeds: the paper reports one run, the model's single
// seeds scatter around it (over 100 seeds, e.g. straightaway 0.53-0.86 mm).
double median_over_seeds(const std::string& scenario, const std::function<std::optional<double>(const RunMetrics&)>& metric,
                         int seeds = 9) {
  std::vector<double> v;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Outcome o = simulate(scenario, {{"seed", seed}});
    if (const auto x = metric(o.metrics)) v.push_back(*x);
  }
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(SimRuns, MagneticCompletesThePaperTrackBalanced) {
  Outcome o = simulate("paper-magnetic.json");
  EXPECT_EQ(o.run.end_reason, sim::EndReason::completed);
  EXPECT_EQ(o.metrics.status, RunStatus::completed);
  EXPECT_NEAR(o.metrics.distance_mm, 2742, 5);
  EXPECT_TRUE(o.run.hall_calibrated);
  // Paper: pitch std < 1.1 deg, about 20 s for the run.
  EXPECT_LT(*o.metrics.pitch_std_deg, 1.1);
  EXPECT_NEAR(o.metrics.duration_s, 20.0, 2.0);
  // Tracking stays well inside the array's reach everywhere.
  EXPECT_LT(*o.metrics.primary.overall.max_abs_mm, 25.0);
  // The paper's magnetic column, medians within 25 %.
  const std::string sc = "paper-magnetic.json";
  EXPECT_NEAR(median_over_seeds(sc, [](const RunMetrics& m) { return m.primary.curve.steady_state_mm; }), 1.5, 0.375);
  EXPECT_NEAR(median_over_seeds(sc, [](const RunMetrics& m) { return m.primary.overall.iae_mm_s; }), 30.9, 0.25 * 30.9);
  EXPECT_NEAR(median_over_seeds(sc, [](const RunMetrics& m) { return m.primary.straight.stats.max_abs_mm; }), 0.6, 0.15);
  EXPECT_NEAR(median_over_seeds(sc, [](const RunMetrics& m) { return m.primary.turn90.stats.max_abs_mm; }), 8.0, 2.0);
  EXPECT_NEAR(median_over_seeds(sc, [](const RunMetrics& m) { return m.primary.light_zone.stats.max_abs_mm; }), 8.2, 2.05);
  EXPECT_NEAR(median_over_seeds(sc, [](const RunMetrics& m) { return m.primary.overall.rmse_mm; }), 2.14, 0.535);
}

TEST(SimRuns, IrLosesTheTrackInTheLightZone) {
  Outcome o = simulate("paper-ir.json");
  EXPECT_EQ(o.metrics.status, RunStatus::track_lost);
  // Paper: track lost at 789 mm; the band the issue asks for is 700-880 mm.
  EXPECT_GE(o.metrics.distance_mm, 700);
  EXPECT_LE(o.metrics.distance_mm, 880);
  // Paper: first 90-degree turn max 16 mm and straightaway 1.8 mm (+-25 %). The IR runs
  // are short and scatter more (a three-level limit cycle): 25 seeds.
  const std::string sc = "paper-ir.json";
  EXPECT_NEAR(median_over_seeds(sc, [](const RunMetrics& m) { return m.primary.turn90.stats.max_abs_mm; }, 25), 16.0, 4.0);
  EXPECT_NEAR(median_over_seeds(sc, [](const RunMetrics& m) { return m.primary.straight.stats.max_abs_mm; }, 25), 1.8, 0.45);
}

// The physics step is small enough: the paper runs' metrics at the default 500 Hz agree
// with 4 kHz (the stepper command is resolved inside each step, so the STEP staircase
// does not alias with the step size). Means over seeds: the IR loop's three-level
// comparator makes single runs sensitive to the last bit, so a change of step gives
// another draw from the same spread (RMSE sd ~0.2 mm a run); 12 seeds keep the means'
// noise under the 3 % band (measured: 0.5 % apart).
TEST(SimRuns, MetricsConvergeInThePhysicsRate) {
  struct Case {
    const char* scenario;
    double tol;
    int seeds;
  };
  for (const Case& c : {Case{"paper-magnetic.json", 0.01, 5}, Case{"paper-ir.json", 0.03, 12}}) {
    double turn[2] = {}, rmse[2] = {}, pitch[2] = {}, dist[2] = {};
    const double n = c.seeds;
    for (int seed = 1; seed <= c.seeds; ++seed) {
      for (int k = 0; k < 2; ++k) {
        const Outcome o = simulate(c.scenario, {{"seed", seed}, {"physics_rate_hz", k == 1 ? 4000 : 500}});
        turn[k] += *o.metrics.primary.turn90.stats.max_abs_mm / n;
        rmse[k] += *o.metrics.primary.overall.rmse_mm / n;
        pitch[k] += *o.metrics.pitch_std_deg / n;
        dist[k] += o.metrics.distance_mm / n;
      }
    }
    const std::string sc = c.scenario;
    EXPECT_NEAR(turn[0], turn[1], c.tol * turn[1]) << sc << " " << turn[0] << " " << turn[1];
    EXPECT_NEAR(rmse[0], rmse[1], c.tol * rmse[1]) << sc << " " << rmse[0] << " " << rmse[1];
    EXPECT_NEAR(pitch[0], pitch[1], 0.02) << sc;
    EXPECT_NEAR(dist[0], dist[1], 5) << sc;
  }
}

// Over 100 seeds (sensor spreads, noise, biases, start tilt): magnetic completes in at
// least 99 %, IR fails in the light zone in at least 95 %.
TEST(SimRuns, RobustnessOverAHundredSeeds) {
  auto count = [](const std::string& scenario, const std::function<bool(const RunMetrics&)>& pred) {
    int n = 0;
    for (int seed = 1; seed <= 100; ++seed) {
      Outcome o = simulate(scenario, {{"seed", seed}});
      n += pred(o.metrics);
    }
    return n;
  };
  EXPECT_GE(count("paper-magnetic.json", [](const RunMetrics& m) { return m.status == RunStatus::completed; }), 99);
  EXPECT_GE(count("paper-ir.json", [](const RunMetrics& m) {
              return m.status == RunStatus::track_lost && m.distance_mm >= 740 && m.distance_mm <= 1163;
            }), 95);
}

// Steps are lost only when a motion asks more torque than the motor has: never with the
// paper's motors at its speed, but with motors a tenth as strong driven at 400 mm/s.
TEST(SimRuns, WeakMotorsDrivenHardLoseSteps) {
  const Outcome paper = simulate("paper-magnetic.json");
  EXPECT_EQ(paper.run.full_steps_lost[0] + paper.run.full_steps_lost[1], 0);
  const Outcome weak = simulate("paper-magnetic.json", {{"robot.stepper.holding_torque_nm", 0.03},
                                                        {"robot.firmware.balance.cruise_speed_mm_s", 400}});
  const auto lost = std::abs(weak.run.full_steps_lost[0]) + std::abs(weak.run.full_steps_lost[1]);
  EXPECT_GE(lost, 4);
  EXPECT_EQ(lost % 4, 0) << "a hybrid stepper slips whole electrical cycles, four full steps each";
}

TEST(SimRuns, TheLightIsTheMechanism) {
  // IR with the spotlight switched off completes.
  Outcome dark = simulate("paper-ir.json", {{"environment.light_zones_enabled", false}});
  EXPECT_EQ(dark.metrics.status, RunStatus::completed);
  // Magnetic under 100,000 lux behaves exactly as under 12,000: light has no path in.
  Outcome base = simulate("paper-magnetic.json");
  Outcome bright = simulate("paper-magnetic.json", {{"environment.light_zone_lux", 100000}});
  EXPECT_EQ(bright.metrics.status, RunStatus::completed);
  EXPECT_DOUBLE_EQ(*bright.metrics.primary.overall.rmse_mm, *base.metrics.primary.overall.rmse_mm);
  EXPECT_DOUBLE_EQ(*bright.metrics.primary.light_zone.stats.max_abs_mm, *base.metrics.primary.light_zone.stats.max_abs_mm);
}

TEST(SimRuns, SameSeedSameBytesOtherSeedOtherRun) {
  auto csv = [](int seed) {
    Outcome o = simulate("paper-magnetic.json", {{"seed", seed}});
    return format_telemetry_csv(o.run.telemetry);
  };
  const std::string a = csv(5), b = csv(5), c = csv(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SimRuns, SingleCoreSchedulingCostsBalanceJitter) {
  auto with = [](bool dual, double nav_us) {
    return simulate("paper-magnetic.json", {{"robot.scheduler.dual_core", dual}, {"robot.scheduler.nav_exec_override_us", nav_us}});
  };
  Outcome dual = with(true, 8000), single = with(false, 8000), single_fast = with(false, 1000);
  // Dual core: the balance period sees only interrupt latency, whatever navigation costs.
  EXPECT_LT(dual.run.max_balance_period_jitter_us, 100);
  EXPECT_LT(with(true, 15000).run.max_balance_period_jitter_us, 100);
  // Single core: every fourth tick starts late by the navigation time.
  EXPECT_GT(single.run.max_balance_period_jitter_us, 7000);
  EXPECT_GT(single_fast.run.max_balance_period_jitter_us, 900);
  EXPECT_LT(single_fast.run.max_balance_period_jitter_us, 1200);
  // The robot still balances: the controller integrates over the real dt, and the
  // pendulum (~1 Hz) is slow next to even a stretched loop. (Measured, not assumed.)
  EXPECT_EQ(single.metrics.status, RunStatus::completed);
}

TEST(SimRuns, ADivergentControllerEndsAsFellNeverNaN) {
  // No balance at all.
  Outcome o = simulate("paper-magnetic.json", {{"robot.firmware.balance.kp_mm_s2_per_deg", 0.0},
                                               {"robot.firmware.balance.kd_mm_s2_per_dps", 0.0}});
  EXPECT_EQ(o.run.end_reason, sim::EndReason::fell);
  EXPECT_LT(o.run.duration_s, 5.0);
  for (const auto& col : o.run.telemetry.columns) {
    for (double v : col) ASSERT_TRUE(std::isfinite(v));
  }
}

}  // namespace
}  // namespace magnav
