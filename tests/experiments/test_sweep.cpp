// Sweeps, the resume cache and the thread pool, in process.
#include <atomic>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/concurrency.hpp"
#include "core/error.hpp"
#include "experiments/run_cache.hpp"
#include "experiments/scoring.hpp"
#include "experiments/sweep.hpp"
#include "sim/simulator.hpp"
#include "tests/support/test_support.hpp"

namespace magnav::experiments {
namespace {

sim::ScenarioSpec ir() { return sim::load_scenario_spec_file(test::source_path("scenarios/paper-ir.json")); }

TEST(Sweep, EachPointIsTheScenarioWithItsValuesLastAxisFastest) {
  const SweepSpec spec = make_sweep(
      "s", ir(), {7, 8},
      {{"environment.light_zone_lux", {500, 20000}}, {"robot.firmware.steering.kp_mm_s_per_mm", {10, 20, 30}}},
      "s.json");
  ASSERT_EQ(spec.points.size(), 6u);
  EXPECT_DOUBLE_EQ(spec.points[0].track.light_zones[0].lux, 500);
  EXPECT_EQ(spec.points[0].spec.robot.firmware.steering.kp_mm_s_per_mm, 10.0f);
  EXPECT_EQ(spec.points[1].spec.robot.firmware.steering.kp_mm_s_per_mm, 20.0f);
  EXPECT_DOUBLE_EQ(spec.points[5].track.light_zones[0].lux, 20000);
  EXPECT_EQ(spec.points[5].spec.robot.firmware.steering.kp_mm_s_per_mm, 30.0f);
  const auto runs = expand_sweep(spec);
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[3].point, 1u);
  EXPECT_EQ(runs[3].seed, 8u);
  EXPECT_EQ(sweep_scenario(spec, runs[3]).spec.seed, 8u);
  EXPECT_EQ(runs[3].grid_values[1], 20);
  // A bad value is named by its place in the sweep.
  try {
    make_sweep("s", ir(), {1}, {{"robot.firmware.steering.kp_mm_s_per_mm", {10, -1}}}, "s.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("s.json: /grid/robot.firmware.steering.kp_mm_s_per_mm/1: must be >= 0", 0),
              0u)
        << e.what();
  }
}

TEST(Sweep, TheFingerprintFollowsWhatTheSweepComputes) {
  const SweepSpec a = make_sweep("a", ir(), {1, 2}, {}, "");
  SweepSpec b = make_sweep("b", ir(), {1, 2}, {}, "");
  EXPECT_EQ(sweep_fingerprint(a), sweep_fingerprint(b)) << "the name does not change what runs";
  b.scenario.robot.plant.body_mass_kg += 0.1;
  EXPECT_NE(sweep_fingerprint(a), sweep_fingerprint(b));
  const SweepSpec c = make_sweep("a", ir(), {1, 3}, {}, "");
  EXPECT_NE(sweep_fingerprint(a), sweep_fingerprint(c));
  // The same files in another checkout (another path to the same track): the same sweep.
  SweepSpec moved = make_sweep("a", ir(), {1, 2}, {}, "");
  moved.scenario.track_source = "/elsewhere/scenarios/tracks/paper.json";
  EXPECT_EQ(sweep_fingerprint(a), sweep_fingerprint(moved));
  // Another track is another sweep, whatever its path.
  SweepSpec other = make_sweep("a", ir(), {1, 2}, {}, "");
  other.scenario.declared_track.line_width_mm += 1.0;
  EXPECT_NE(sweep_fingerprint(a), sweep_fingerprint(other));
}

TEST(RunCache, AScoredRunReadsBackAsWrittenAndOtherSweepsAreIgnored) {
  sim::Scenario sc = sim::compile_scenario(ir());
  sc.spec.end.time_limit_s = 2.0;
  const ScoredRun run = score_run(sim::run_scenario(sc), sc);
  test::TempDir dir;
  RunCache cache(dir.file("runs"), "abc");
  EXPECT_FALSE(cache.load(4).has_value());
  cache.store(4, run);
  const auto back = cache.load(4);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(scored_run_to_json(*back), scored_run_to_json(run));
  EXPECT_EQ(back->simulation.end_reason, run.simulation.end_reason);
  EXPECT_FALSE(RunCache(dir.file("runs"), "other").load(4).has_value());
  dir.write("runs/run-5.json", "{\"sweep_fingerprint\": \"abc\", \"metrics\": {\"status\": 1}}");
  EXPECT_FALSE(cache.load(5).has_value()) << "a file that does not read is run again";
}

// A scored run's simulation block is read as strictly as its metrics: each bad field is
// named by its JSON path.
TEST(ScoredRunJson, ABadSimulationFieldIsNamedByItsPath) {
  sim::Scenario sc = sim::compile_scenario(ir());
  sc.spec.end.time_limit_s = 2.0;
  const nlohmann::json good = scored_run_to_json(score_run(sim::run_scenario(sc), sc));
  EXPECT_EQ(scored_run_to_json(scored_run_from_json(good, "run.json")), good);
  const auto error_of = [&](const char* key, const nlohmann::json& v) {
    nlohmann::json bad = good;
    bad["simulation"][key] = v;
    try {
      scored_run_from_json(bad, "run.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("read");
  };
  EXPECT_EQ(error_of("seed", -3), "run.json: /simulation/seed: expected an unsigned integer");
  EXPECT_EQ(error_of("end_reason", "bored"), "run.json: /simulation/end_reason: unknown end reason \"bored\"");
  EXPECT_EQ(error_of("full_steps_lost", nlohmann::json::array({0, "x"})),
            "run.json: /simulation/full_steps_lost/1: expected an integer");
  EXPECT_EQ(error_of("hall_calibrated", 1), "run.json: /simulation/hall_calibrated: expected a boolean");
  nlohmann::json none = good;
  none.erase("simulation");
  EXPECT_THROW(scored_run_from_json(none, "run.json"), InputError);
}

// A run scored again along another rule's regions from its alignment gives what scoring it
// afresh along them gives, to the byte of metrics.json: for the paper's runs (one lost, one
// completed), a run on a track with junctions, and a run too short to align.
TEST(Scoring, MetricsAlongAnotherRuleFromTheAlignmentAreThoseOfScoringAfresh) {
  std::vector<sim::Scenario> cases;
  for (const char* name : {"paper-ir.json", "paper-magnetic.json", "junction-route.json"}) {
    cases.push_back(sim::load_scenario_file(test::source_path(std::string("scenarios/") + name)));
  }
  sim::ScenarioSpec short_run = cases[0].spec;
  sim::set_scenario_value(short_run, "end.time_limit_s", 0.1, {"test", ""});  // 20 samples: too few to align
  cases.push_back(sim::compile_scenario(short_run));
  std::size_t unaligned = 0;
  RegionRule wide;
  wide.turn_after_mm = 520;
  for (const sim::Scenario& sc : cases) {
    const sim::RunResult run = sim::run_scenario(sc);
    AlignedRun aligned;
    score_run(run, sc, "(in memory)", &aligned);
    unaligned += aligned.t_s.empty() ? 1 : 0;
    const RunMetrics again = metrics_along_rule(aligned, run, sc, wide);
    const RunMetrics fresh = score_run_with_rule(run, sc, wide).metrics;
    EXPECT_EQ(metrics_to_json(again, RunInputs{}).dump(), metrics_to_json(fresh, RunInputs{}).dump()) << sc.spec.name;
  }
  EXPECT_EQ(unaligned, 1u) << "the short run is the case that has no alignment";
}

TEST(ThreadPool, EveryItemOnceAndTheFirstFailureRethrown) {
  for (int jobs : {1, 2, 4}) {
    std::vector<std::atomic<int>> seen(1000);
    parallel_for(seen.size(), jobs, [&](std::size_t i) { ++seen[i]; });
    for (const auto& s : seen) ASSERT_EQ(s.load(), 1) << jobs;
  }
  for (int jobs : {1, 2}) {
    std::atomic<int> after{0};
    EXPECT_THROW(parallel_for(1000, jobs,
                              [&](std::size_t i) {
                                if (i == 10) throw std::runtime_error("boom");
                                if (i > 10) ++after;
                              }),
                 std::runtime_error);
    if (jobs == 1) {
      EXPECT_EQ(after.load(), 0) << "work stops being handed out after a failure";
    }
  }
  std::atomic<bool> stop{true};
  std::atomic<int> ran{0};
  parallel_for(
      100, 2, [&](std::size_t) { ++ran; }, &stop);
  EXPECT_EQ(ran.load(), 0);
}

// The simulator stops by the analysis's own rule (core/run_status.hpp): the rule over the
// telemetry it wrote confirms the loss exactly after_loss_s before the run ended.
TEST(EndRule, TheSimulatorStopsWhereTheRuleOverItsTelemetryConfirmsTheLoss) {
  const sim::Scenario sc = sim::compile_scenario(ir());
  const sim::RunResult run = sim::run_scenario(sc);
  ASSERT_EQ(run.end_reason, sim::EndReason::track_lost);
  EXPECT_EQ(score_run(run, sc).metrics.status, RunStatus::track_lost);
  const auto& t = *run.telemetry.column(TelemetryColumn::t_s);
  const auto& flag = *run.telemetry.column(TelemetryColumn::line_lost);
  const auto& e = *run.telemetry.column(TelemetryColumn::e_true_mm);
  LineLossDetector loss(sc.spec.end.rule.lost_time_s);
  double confirmed = -1;
  for (std::size_t i = 0; i < t.size() && confirmed < 0; ++i) {
    if (loss.update(i, t[i], line_lost_at(sc.spec.end.rule, flag[i] != 0, e[i]))) confirmed = t[i];
  }
  ASSERT_GT(confirmed, 0);
  // The monitor sees each row when the balance task emits it, up to its execution time
  // after the row's stamp, and checks at the next event: one balance period later at most.
  const auto& sched = sc.spec.robot.scheduler;
  const double slack_s = 1.0 / sc.spec.robot.firmware.balance.rate_hz +
                         (sched.balance_exec_us + sched.balance_exec_jitter_us + sched.release_jitter_us) * 1e-6;
  EXPECT_NEAR(run.duration_s, confirmed + sc.spec.end.after_loss_s, slack_s);
}

}  // namespace
}  // namespace magnav::experiments
