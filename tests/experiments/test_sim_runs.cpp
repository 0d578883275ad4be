// End-to-end: the paper's scenarios through the simulator, the firmware inside it, and
// the analysis. These tests assert physics, invariants and the model's own regression; the
// paper's numbers are what `magnav validate` compares the model with, never asserted here.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/telemetry.hpp"
#include "core/track_route.hpp"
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
  sim::ScenarioSpec spec = sim::load_scenario_spec_file(test::source_path("scenarios/" + scenario));
  for (const auto& [path, value] : edits) sim::set_scenario_value(spec, path, value, {"test", path});
  const sim::Scenario sc = sim::compile_scenario(spec);
  Outcome o;
  o.run = sim::run_scenario(sc);
  o.metrics = experiments::score_run(o.run, sc).metrics;
  return o;
}

// Medians and spreads over seeds: the model's own record of itself.
struct SeedSpread {
  double median = NAN, iqr = 0;
  std::size_t n = 0;
};

SeedSpread over_seeds(const std::string& scenario,
                      const std::function<std::optional<double>(const RunMetrics&)>& metric, int seeds) {
  std::vector<double> v;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Outcome o = simulate(scenario, {{"seed", seed}});
    if (const auto x = metric(o.metrics)) v.push_back(*x);
  }
  SeedSpread s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.iqr = v[v.size() * 3 / 4] - v[v.size() / 4];
  return s;
}

TEST(SimRuns, MagneticCompletesThePaperTrackBalanced) {
  Outcome o = simulate("paper-magnetic.json");
  const sim::Scenario sc = sim::load_scenario_file(test::source_path("scenarios/paper-magnetic.json"));
  EXPECT_EQ(o.run.end_reason, sim::EndReason::completed);
  EXPECT_EQ(o.metrics.status, RunStatus::completed);
  EXPECT_NEAR(o.metrics.distance_mm, sc.track.length_mm, 5);
  EXPECT_TRUE(o.run.hall_calibrated);
  // The run takes about the line's length at the cruise speed (within 10 %: the robot cuts
  // the corners, and the start ramps up).
  const double cruise = sc.spec.robot.firmware.balance.cruise_speed_mm_s;
  const double expected_s = (sc.track.length_mm - sc.spec.start_s_mm) / cruise;
  EXPECT_NEAR(o.metrics.duration_s.value(), expected_s, 0.1 * expected_s);
  // It balances well inside the firmware's tilt clamp, and tracks inside the array's reach.
  EXPECT_LT(*o.metrics.pitch_std_deg, sc.spec.robot.firmware.balance.max_tilt_deg / 4);
  EXPECT_LT(*o.metrics.primary.overall.max_abs_mm, sc.spec.robot.geometry.hall_positions_mm[0]);
}

TEST(SimRuns, IrLosesTheTrackInTheLightZone) {
  Outcome o = simulate("paper-ir.json");
  EXPECT_EQ(o.metrics.status, RunStatus::track_lost);
  // Where the spotlight is: from its soft edge to the far side of the disc.
  const Track t = sim::load_scenario_file(test::source_path("scenarios/paper-ir.json")).track;
  ASSERT_EQ(t.light_zones.size(), 1u);
  const LightZone& z = t.light_zones[0];
  const double centre_s = project_to_track(t, z.centre).s_mm;
  EXPECT_GE(o.metrics.distance_mm, centre_s - z.radius_mm - z.edge_mm);
  EXPECT_LE(o.metrics.distance_mm, centre_s + z.radius_mm);
  // And only there: in the dark the same robot completes (SimRuns.TheLightIsTheMechanism).
}

// The model's own regression: medians over nine seeds of the figures Table I reads, against
// the record in tests/golden/model-medians.json, each within its own seed noise (the
// interquartile range over sqrt(n), about the median's standard error). A change of the
// model beyond its noise fails until it is recorded anew, on purpose:
//   MAGNAV_RECORD_MODEL=1 build/tests/magnav_experiments_tests --gtest_filter=ModelRegression.*
TEST(ModelRegression, MediansOverNineSeedsMatchTheRecord) {
  using Metric = std::function<std::optional<double>(const RunMetrics&)>;
  // Each column on its declared channel (paper/table_columns.hpp): the magnetic robot's own
  // estimate, the IR robot's physical error.
  const auto est = [](const RunMetrics& m) { return *metrics_on_channel(m, Channel::estimated); };
  const std::vector<std::tuple<std::string, std::string, Metric>> figures = {
      {"paper-magnetic.json", "straight_max_mm",
       [&](const RunMetrics& m) { return est(m).primary.kind(RegionKind::straight).stats.max_abs_mm; }},
      {"paper-magnetic.json", "turn90_max_mm",
       [&](const RunMetrics& m) { return est(m).primary.kind(RegionKind::turn90).stats.max_abs_mm; }},
      {"paper-magnetic.json", "light_zone_max_mm",
       [&](const RunMetrics& m) { return est(m).primary.kind(RegionKind::light_zone).stats.max_abs_mm; }},
      {"paper-magnetic.json", "curve_steady_mm",
       [&](const RunMetrics& m) { return est(m).primary.kind(RegionKind::curve).steady_state_mm; }},
      {"paper-magnetic.json", "rmse_mm", [&](const RunMetrics& m) { return est(m).primary.overall.rmse_mm; }},
      {"paper-magnetic.json", "iae_mm_s",
       [&](const RunMetrics& m) { return std::optional<double>(est(m).primary.overall.abs_integral); }},
      {"paper-magnetic.json", "true_rmse_mm", [](const RunMetrics& m) { return m.primary.overall.rmse_mm; }},
      {"paper-magnetic.json", "pitch_std_deg", [](const RunMetrics& m) { return m.pitch_std_deg; }},
      {"paper-ir.json", "straight_max_mm",
       [](const RunMetrics& m) { return m.primary.kind(RegionKind::straight).stats.max_abs_mm; }},
      {"paper-ir.json", "turn90_max_mm",
       [](const RunMetrics& m) { return m.primary.kind(RegionKind::turn90).stats.max_abs_mm; }},
      {"paper-ir.json", "distance_mm", [](const RunMetrics& m) { return std::optional<double>(m.distance_mm); }},
  };
  const std::string file = test::source_path("tests/golden/model-medians.json");
  const bool record = std::getenv("MAGNAV_RECORD_MODEL") != nullptr;
  nlohmann::json stored = record ? nlohmann::json::object() : nlohmann::json::parse(test::slurp(file));
  for (const auto& [scenario, name, metric] : figures) {
    const SeedSpread s = over_seeds(scenario, metric, 9);
    const double tolerance = std::max(1e-9, s.iqr / std::sqrt(static_cast<double>(s.n)));
    if (record) {
      stored[scenario][name] = {{"median", s.median}, {"tolerance", tolerance}, {"seeds", s.n}};
      continue;
    }
    ASSERT_TRUE(stored[scenario].contains(name)) << scenario << " " << name << ": not recorded";
    const double was = stored[scenario][name]["median"].get<double>(),
                 tol = stored[scenario][name]["tolerance"].get<double>();
    EXPECT_NEAR(s.median, was, tol) << scenario << " " << name << " moved beyond its seed noise";
  }
  if (record) {
    std::ofstream(file) << stored.dump(2) << "\n";
    GTEST_SKIP() << "recorded " << file;
  }
}

// The physics step is small enough: the paper runs' metrics at the default rate (200 Hz:
// one step a balance period) agree with 4 kHz (the STEP staircase is integrated at its mean
// inside each step, so it does not alias with the step size). Medians over seeds: the IR
// loop's three-level comparator makes single runs sensitive to the last bit, so a change of
// step gives another draw from the same spread (RMSE sd ~0.2 mm a run), and that spread has
// a second mode, a loss at the first turn in about one IR run in fifty at any step size
// (100 seeds: 0-3 at 200, 400 and 4000 Hz), which a mean of a dozen runs cannot absorb.
TEST(SimRuns, MetricsConvergeInThePhysicsRate) {
  struct Case {
    const char* scenario;
    double tol;
    int seeds;
  };
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]);
  };
  for (const Case& c : {Case{"paper-magnetic.json", 0.01, 5}, Case{"paper-ir.json", 0.03, 12}}) {
    std::vector<double> turn[2], rmse[2], pitch[2], dist[2];
    for (int seed = 1; seed <= c.seeds; ++seed) {
      for (int k = 0; k < 2; ++k) {
        Edits edits = {{"seed", seed}};
        if (k == 1) edits.push_back({"physics_rate_hz", 4000});
        const Outcome o = simulate(c.scenario, edits);
        turn[k].push_back(*o.metrics.primary.kind(RegionKind::turn90).stats.max_abs_mm);
        rmse[k].push_back(*o.metrics.primary.overall.rmse_mm);
        pitch[k].push_back(*o.metrics.pitch_std_deg);
        dist[k].push_back(o.metrics.distance_mm);
      }
    }
    const std::string sc = c.scenario;
    const double turn_ref = median(turn[1]), rmse_ref = median(rmse[1]);
    EXPECT_NEAR(median(turn[0]), turn_ref, c.tol * turn_ref) << sc << " " << median(turn[0]) << " " << turn_ref;
    EXPECT_NEAR(median(rmse[0]), rmse_ref, c.tol * rmse_ref) << sc << " " << median(rmse[0]) << " " << rmse_ref;
    EXPECT_NEAR(median(pitch[0]), median(pitch[1]), 0.02) << sc;
    EXPECT_NEAR(median(dist[0]), median(dist[1]), 5) << sc;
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
  // Lost in the light zone: from the spotlight's soft edge (769 mm) to the disc's far side.
  EXPECT_GE(count("paper-ir.json",
                  [](const RunMetrics& m) {
                    return m.status == RunStatus::track_lost && m.distance_mm >= 769 && m.distance_mm <= 1163;
                  }),
            95);
}

// Steps are lost only when a motion asks more torque than the motor has: never with the
// paper's motors at its speed, but with motors a sixteenth as strong driven at 400 mm/s into
// a sharp corner (at a tenth, 0.03 N m, the slip is marginal: about one seed in twenty keeps
// every step; round a bent strip's 50 mm arc the turn asks too little to slip).
TEST(SimRuns, WeakMotorsDrivenHardLoseSteps) {
  const Outcome paper = simulate("paper-magnetic.json");
  EXPECT_EQ(paper.run.full_steps_lost[0] + paper.run.full_steps_lost[1], 0);
  const Outcome weak = simulate("paper-magnetic.json", {{"robot.stepper.holding_torque_nm", 0.02},
                                                        {"robot.firmware.balance.cruise_speed_mm_s", 400},
                                                        {"environment.strip.corner_radius_mm", 0}});
  const auto lost = std::abs(weak.run.full_steps_lost[0]) + std::abs(weak.run.full_steps_lost[1]);
  EXPECT_GE(lost, 4);
  EXPECT_EQ(lost % 4, 0) << "a hybrid stepper slips whole electrical cycles, four full steps each";
}

// An IMU board mounted 2 degrees tilted: the firmware's pitch estimate is off by the tilt
// while balancing, unless it levels at start (held upright while it calibrates), when the
// estimate follows the true pitch.
TEST(SimRuns, LevellingAtStartTrimsTheBoardsMountingTilt) {
  const auto mean_estimate_error = [](const Outcome& o) {
    const auto* est = o.run.telemetry.column(TelemetryColumn::pitch_deg);
    const auto* truth = o.run.telemetry.column(TelemetryColumn::pitch_true_deg);
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = est->size() / 2; i < est->size(); ++i, ++n) sum += (*est)[i] - (*truth)[i];
    return sum / static_cast<double>(n);
  };
  constexpr double kTiltDeg = 2.0;
  const Edits tilted = {{"robot.imu.mount_pitch_deg", kTiltDeg}, {"robot.imu.accel_cross_axis", 0.0}};
  Edits levelled = tilted;
  levelled.emplace_back("robot.firmware.estimation.level_at_start", 1);
  const double off = mean_estimate_error(simulate("paper-magnetic.json", tilted));
  const double trimmed = mean_estimate_error(simulate("paper-magnetic.json", levelled));
  EXPECT_GT(std::fabs(off), 0.9 * kTiltDeg) << "the tilt shows in the estimate: " << off;
  EXPECT_LT(std::fabs(trimmed), 0.1 * kTiltDeg) << "levelled at start, it does not: " << trimmed;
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
  EXPECT_DOUBLE_EQ(*bright.metrics.primary.kind(RegionKind::light_zone).stats.max_abs_mm,
                   *base.metrics.primary.kind(RegionKind::light_zone).stats.max_abs_mm);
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
    return simulate("paper-magnetic.json",
                    {{"robot.scheduler.dual_core", dual}, {"robot.scheduler.nav_exec_override_us", nav_us}});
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

namespace magnav {
namespace {

// Every route of the bundled junction track (the main line, the bypass, the spur, both),
// each with the table a user would write from the layout: at a tag before a fork the
// branch's side when it is taken, the other side when not; on the bypass its own (right)
// strip into the merge; stop at the route's last tag. Each is driven as planned.
TEST(JunctionRuns, EveryRouteOfTheBundledTrackIsTakenAsPlanned) {
  const sim::Scenario base = sim::load_scenario_file(test::source_path("scenarios/junction-route.json"));
  const double axle_start = base.spec.start_s_mm - base.spec.robot.geometry.lookahead_mm;
  const auto side_of = [&](const TrackBranch& b) {
    // Left of the main line where it forks: its point 100 mm in lies at positive lateral offset.
    const Pose2 at = track_pose_at(base.layout, b.from_s_mm);
    const Vec2 p = track_pose_at(b.path, 100.0).position - at.position;
    return cross(unit_from_heading(at.heading_rad), p) > 0.0 ? fw::RouteAction::left : fw::RouteAction::right;
  };
  const auto other = [](fw::RouteAction a) {
    return a == fw::RouteAction::left ? fw::RouteAction::right : fw::RouteAction::left;
  };
  for (const std::vector<std::string>& route :
       std::vector<std::vector<std::string>>{{}, {"bypass"}, {"spur"}, {"bypass", "spur"}}) {
    sim::ScenarioSpec spec = base.spec;
    spec.route = route;
    const Track laid = route_track(base.layout, route);
    fw::RouteParams& table = spec.robot.firmware.route;
    table = {};
    for (const TrackTag& tag : laid.tags) {
      fw::RouteAction action = fw::RouteAction::centre;
      // The next fork ahead of the tag on the route, if one comes before the next tag.
      for (const TrackBranch* b : branches_in_order(base.layout)) {
        const bool on_branch = std::find(route.begin(), route.end(), b->name) != route.end();
        const TrackTag& source = *std::find_if(base.layout.tags.begin(), base.layout.tags.end(),
                                               [&](const TrackTag& t) { return t.id == tag.id; });
        if (source.branch == b->name) action = side_of(*b);  // on a branch: its own strip to its merge or end
        if (source.branch.empty() && b->from_s_mm > source.at_s_mm && b->from_s_mm - source.at_s_mm < 400.0) {
          action = on_branch ? side_of(*b) : other(side_of(*b));
        }
      }
      table.tag_id[table.entries] = static_cast<float>(tag.id);
      table.action[table.entries] = static_cast<float>(action);
      table.tag_s_mm[table.entries] = static_cast<float>(tag.at_s_mm - axle_start);
      ++table.entries;
    }
    table.action[table.entries - 1] = static_cast<float>(fw::RouteAction::stop);
    spec.route_end_tag = static_cast<int>(table.tag_id[table.entries - 1]);
    const sim::Scenario sc = sim::compile_scenario(spec);
    const sim::RunResult run = sim::run_scenario(sc);
    const experiments::ScoredRun scored = experiments::score_run(run, sc);
    std::string name;
    for (const std::string& b : route) name += b + " ";
    EXPECT_EQ(run.route_entries_done, table.entries) << name;
    ASSERT_TRUE(scored.metrics.route && scored.metrics.route->taken) << name;
    EXPECT_EQ(*scored.metrics.route->taken, route) << name;
    EXPECT_EQ(scored.metrics.status, RunStatus::completed) << name << scored.metrics.status_reason;
  }
}

// A robot that takes the wrong branch is caught by the analysis along the planned route:
// its table keeps it on the main line at the first fork while the scenario plans the
// bypass, so its error along the route leaves the line there and the run is lost, not
// scored as a small lateral error.
TEST(JunctionRuns, AWrongBranchIsDetectedAlongThePlannedRoute) {
  sim::Scenario sc = sim::load_scenario_file(test::source_path("scenarios/junction-route.json"));
  const experiments::ScoredRun planned = experiments::score_run(sim::run_scenario(sc), sc);
  const TrackBranch* spur = find_branch(sc.layout, "spur");
  ASSERT_NE(spur, nullptr);
  EXPECT_GT(planned.metrics.distance_mm, sc.track.length_mm - spur->path.length_mm + 200.0);  // well onto the spur
  ASSERT_TRUE(planned.metrics.route.has_value());
  EXPECT_EQ(planned.metrics.route->planned, sc.spec.route);
  EXPECT_EQ(planned.metrics.route->taken, sc.spec.route);
  sc.spec.robot.firmware.route.action[0] = 0;  // at tag 1: straight on, not onto the bypass
  const experiments::ScoredRun wrong = experiments::score_run(sim::run_scenario(sc), sc);
  EXPECT_EQ(wrong.metrics.status, RunStatus::track_lost);
  ASSERT_TRUE(wrong.metrics.route.has_value());
  ASSERT_TRUE(wrong.metrics.route->taken.has_value());
  EXPECT_TRUE(wrong.metrics.route->taken->empty());  // straight on at the fork, and lost along the plan there
  const nlohmann::json j = experiments::scored_run_to_json(wrong);
  EXPECT_EQ(j["route"]["as_planned"], false) << j["route"].dump();
  const TrackBranch* bypass = find_branch(sc.layout, "bypass");
  ASSERT_NE(bypass, nullptr);
  EXPECT_LT(wrong.metrics.distance_mm, bypass->from_s_mm + 300.0);
  EXPECT_GT(wrong.metrics.distance_mm, bypass->from_s_mm - 100.0);
}

}  // namespace
}  // namespace magnav
