// The simulator's parts on their own: the physics state, the task timeline, the telemetry
// recorder and the end monitor.
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/target/hal_stream.hpp"
#include "sim/end_monitor.hpp"
#include "sim/hal_recording.hpp"
#include "sim/robot_physics.hpp"
#include "sim/scenario.hpp"
#include "sim/scheduler.hpp"
#include "sim/simulator.hpp"
#include "sim/telemetry_recorder.hpp"
#include "tests/support/test_support.hpp"

namespace magnav::sim {
namespace {

// The robot's physics and its end monitor as the simulator makes them from a scenario.
RobotPhysics physics_of(const Scenario& sc, Rng imu, Rng floor) {
  return RobotPhysics(sc.spec.robot, sc.spec.environment.floor, sc.spec.physics_rate_hz,
                      track_pose_at(sc.track, sc.spec.start_s_mm), imu, floor);
}
EndMonitor end_monitor_of(const Scenario& sc) {
  return EndMonitor(sc.spec.end, sc.spec.hold_time_max_s, sc.track.length_mm);
}

const Scenario& magnetic() {
  static const Scenario sc = load_scenario_file(test::source_path("scenarios/paper-magnetic.json"));
  return sc;
}

TEST(RobotPhysics, HeldTheBodyStaysStillReleasedItFallsTheWayItLeans) {
  RobotPhysics p = physics_of(magnetic(), Rng(3), Rng(4));
  const Vec2 start = p.axle_mm();
  // The active sensor starts on the line start_s_mm in, the axle lookahead behind it.
  EXPECT_NEAR(start.x_mm, magnetic().spec.start_s_mm - magnetic().spec.robot.geometry.lookahead_mm, 1e-9);
  p.advance_to(0.0317);
  EXPECT_DOUBLE_EQ(p.t_s(), 0.0317) << "steps land exactly on the target";
  EXPECT_EQ(p.plant().theta_rad, 0.0);
  EXPECT_EQ(p.axle_mm().x_mm, start.x_mm);
  p.release(0.05);
  EXPECT_FALSE(p.held());
  p.advance_to(0.3);  // drivers off: nothing holds it up
  EXPECT_GT(p.plant().theta_rad, 0.1);
  // The sensor point tilts forward and down with the body.
  const MountedPoint m = p.mounted(80, 0);
  EXPECT_LT(m.height_mm, magnetic().spec.robot.geometry.mount_height_mm);
}

// The analytic sub-step: a 5 ms step, which the STEP pulses cross up to a dozen times at
// speed, follows the staircase as a 0.05 ms step does. Open loop from upright, the drivers
// on, the rate changed inside every 5 ms tick as the balance task does, at a crawl, at
// balancing speeds and at cruise: pitch and both wheels within 0.2 % of their motion.
// (Sampling the staircase at the stages' instants instead: pitch off by 0.4-0.6 %.)
TEST(RobotPhysics, AFiveMillisecondStepFollowsTheStepStaircaseAsAFineOneDoes) {
  for (const double base_sps : {40.0, 300.0, 3000.0}) {
    PlantState end[2];
    for (int fine = 0; fine < 2; ++fine) {
      Scenario sc = magnetic();
      sc.spec.environment.floor.roughness_slip_rms = 0.0;  // no random draws: the same motion twice
      sc.spec.physics_rate_hz = fine ? 20000.0 : 200.0;
      RobotPhysics p = physics_of(sc, Rng(3), Rng(4));
      p.command_drivers(true, 0.0);
      p.release(0.0);
      double t = 0.0;
      for (int k = 0; k < 40; ++k) {
        const double sps = base_sps * (1.0 + 0.5 * std::sin(k * 0.7));
        p.command_step_rate(0, sps, t + 0.0003);
        p.command_step_rate(1, -0.5 * sps, t + 0.0003);  // and turning
        t += 0.005;
        p.advance_to(t);
      }
      end[fine] = p.plant();
    }
    const PlantState &coarse = end[0], &ref = end[1];
    EXPECT_NEAR(coarse.theta_rad, ref.theta_rad, 2e-3 * std::abs(ref.theta_rad)) << base_sps << " sps";
    EXPECT_NEAR(coarse.alpha_l_rad, ref.alpha_l_rad, 2e-3 * std::abs(ref.alpha_l_rad)) << base_sps << " sps";
    EXPECT_NEAR(coarse.alpha_r_rad, ref.alpha_r_rad, 2e-3 * std::abs(ref.alpha_r_rad)) << base_sps << " sps";
  }
}

// A capture inside a step (advance_showing) reads the state a fine integration with a
// break there reaches, and leaves the integration itself as it was without the capture.
TEST(RobotPhysics, ACaptureInsideAStepReadsTheStateAFineIntegrationReaches) {
  Scenario sc = magnetic();
  sc.spec.environment.floor.roughness_slip_rms = 0.0;  // no random draws: the same motion each time
  Scenario fine_sc = sc;
  fine_sc.spec.physics_rate_hz = 20000.0;
  RobotPhysics shown = physics_of(sc, Rng(3), Rng(4)), plain = physics_of(sc, Rng(3), Rng(4)),
               fine = physics_of(fine_sc, Rng(3), Rng(4)), split = physics_of(sc, Rng(3), Rng(4));
  RobotPhysics* all[] = {&shown, &plain, &fine, &split};
  double worst_split = 0.0, worst_end = 0.0;
  for (RobotPhysics* p : all) p->command_drivers(true, 0.0), p->release(0.02);
  double t = 0.0, worst_theta = 0.0, worst_mm = 0.0, moved_mm = 0.0;
  for (int k = 0; k < 60; ++k) {
    const double sps = 400.0 * (1.0 + 0.5 * std::sin(k * 0.7));
    for (RobotPhysics* p : all)
      p->command_step_rate(0, sps, t + 0.0003), p->command_step_rate(1, 0.55 * sps, t + 0.0003);
    const double t_view = t + 0.0031, t_end = t + 0.005;
    shown.advance_showing(t_view, t_end);
    fine.advance_to(t_view);
    split.advance_to(t_view);
    worst_split = std::max(worst_split, norm(split.mounted(100.0, 20.0).floor - fine.mounted(100.0, 20.0).floor));
    EXPECT_EQ(shown.t_s(), t_view);
    const Vec2 before = shown.mounted(100.0, 20.0).floor;
    worst_theta = std::max(worst_theta, std::abs(shown.plant().theta_rad - fine.plant().theta_rad));
    worst_mm = std::max(worst_mm, norm(before - fine.mounted(100.0, 20.0).floor));
    EXPECT_THROW(shown.command_step_rate(0, sps, t_view), std::logic_error) << "a command after the stretch's start";
    shown.advance_to(t_end);
    plain.advance_to(t_end);
    fine.advance_to(t_end);
    split.advance_to(t_end);
    worst_end = std::max(worst_end, norm(plain.mounted(100.0, 20.0).floor - fine.mounted(100.0, 20.0).floor));
    moved_mm = std::max(moved_mm, norm(shown.mounted(100.0, 20.0).floor - before));
    // The stretch is integrated as one step whether a capture was shown inside it or not.
    EXPECT_EQ(shown.plant().theta_rad, plain.plant().theta_rad);
    EXPECT_EQ(shown.plant().alpha_l_rad, plain.plant().alpha_l_rad);
    EXPECT_EQ(shown.plant().x_m, plain.plant().x_m);
    t = t_end;
  }
  // The sensor point moves a few tenths of a millimetre in the 1.9 ms after the capture;
  // the continuous extension places it within a hundredth of that.
  // The sensor point moves a tenth of a millimetre or so in the 1.9 ms after the capture;
  // the continuous extension places it about as well as the 5 ms steps place their ends
  // (the integration's own error, open loop here as the body falls), far inside the motion.
  EXPECT_GT(moved_mm, 0.05);
  EXPECT_LT(worst_mm, 1.25 * worst_end) << worst_mm << " mm off the fine integration; the step ends " << worst_end;
  EXPECT_LT(worst_mm, 0.15 * moved_mm);
  EXPECT_LT(worst_theta, 2e-4) << worst_theta << " rad off the fine integration";
  // A break at the capture (what advance_showing saves) is nearer still, at a step's cost.
  EXPECT_LT(worst_split, worst_mm);
}

TEST(TaskTimeline, TheNextImuCaptureIsKnownOnceTheBalanceTickBeforeItIsDone) {
  TaskTimeline t(SchedulerParams{}, 300, 5000, 20000, Rng(1));
  t.schedule_balance_job();
  t.schedule_nav_job();
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const TimelineEvent ev = t.pop_next();
    if (ev.action == TimelineAction::capture_nav) {
      const std::optional<int64_t> next = t.next_imu_capture_before_any_tick_us();
      if (next) {
        EXPECT_GT(*next, ev.t_us);
        EXPECT_LE(*next, ev.t_us + 5100) << "the end of the balance period the capture falls in";
        ++checked;
      }
    }
    if (ev.action == TimelineAction::balance_tick) {
      // The next job is not scheduled yet: nothing is known before its tick.
      EXPECT_FALSE(t.next_imu_capture_before_any_tick_us().has_value());
      t.schedule_balance_job();
      EXPECT_TRUE(t.next_imu_capture_before_any_tick_us().has_value());
    }
    if (ev.action == TimelineAction::capture_imu) {
      EXPECT_FALSE(t.next_imu_capture_before_any_tick_us().has_value()) << "its tick is due first";
    }
    if (ev.action == TimelineAction::nav_tick) t.schedule_nav_job();
  }
  EXPECT_GT(checked, 5);
}

TEST(TaskTimeline, OneCoreDelaysEveryFourthBalanceTickByTheNavigationJob) {
  SchedulerParams dual;
  SchedulerParams single = dual;
  single.dual_core = false;
  for (const SchedulerParams& p : {dual, single}) {
    TaskTimeline t(p, 3000, 5000, 20000, Rng(1));
    t.schedule_balance_job();
    if (p.dual_core) t.schedule_nav_job();
    int64_t last = -1;
    for (int k = 0; k < 400; ++k) {
      const TimelineEvent ev = t.pop_next();
      EXPECT_GE(ev.t_us, last) << "events come in time order";
      last = ev.t_us;
      if (ev.action == TimelineAction::balance_tick) t.schedule_balance_job();
      if (ev.action == TimelineAction::nav_tick && p.dual_core) t.schedule_nav_job();
    }
    const double jitter = t.max_balance_period_jitter_us();
    if (p.dual_core) {
      EXPECT_LT(jitter, p.release_jitter_us + 1) << "two cores: interrupt latency only";
    } else {
      EXPECT_GT(jitter, 2900) << "one core: the navigation job's 3 ms";
      EXPECT_LT(jitter, 3100);
    }
  }
}

TEST(TelemetryRecorder, EveryContractColumnAtFourDecimals) {
  TelemetryRecorder rec;
  fw::TelemetryRecord r{};
  r.s_odom_mm = 12.345678f;
  r.pitch_deg = -0.00001f;
  Truth truth;
  truth.e_true_mm = 1.23456789;
  rec.record(0.0050004, r, truth, 4);
  const TelemetryTable& t = rec.table();
  ASSERT_EQ(t.names.size(), kTelemetryColumnCount);
  for (std::size_t i = 0; i < kTelemetryColumnCount; ++i) EXPECT_EQ(t.names[i], kTelemetryColumns[i]);
  EXPECT_DOUBLE_EQ((*t.column(TelemetryColumn::t_s))[0], 0.005);
  EXPECT_DOUBLE_EQ((*t.column(TelemetryColumn::s_odom_mm))[0], 12.3457);
  EXPECT_DOUBLE_EQ((*t.column(TelemetryColumn::e_true_mm))[0], 1.2346);
  EXPECT_FALSE(std::signbit((*t.column(TelemetryColumn::pitch_deg))[0])) << "no -0 in the file";
  EXPECT_EQ((*t.column(TelemetryColumn::steps_lost))[0], 4);
}

// The loss rule is the analysis's; the run goes on after_loss_s past the confirmation.
TEST(EndMonitor, TheLineLostLongEnoughEndsTheRunAfterLossTimeLater) {
  const Scenario& sc = magnetic();
  RobotPhysics p = physics_of(sc, Rng(1), Rng(2));
  p.release(0.0);
  EndMonitor end = end_monitor_of(sc);
  const double onset = 0.2;
  double ended_at = -1;
  for (int k = 0; k <= 600 && ended_at < 0; ++k) {
    const double t = k * 0.005;
    end.observe_row(t, false, t >= onset - 1e-9 ? 45.0 : 0.0);
    // The body is never advanced: only the monitor's clock (t after release) matters here.
    if (const auto reason = end.check(p, t, 0.0, 100.0)) {
      EXPECT_EQ(*reason, EndReason::track_lost);
      ended_at = t;
    }
  }
  EXPECT_NEAR(ended_at, onset + sc.spec.end.rule.lost_time_s + sc.spec.end.after_loss_s, 0.0051);
  EndMonitor at_end = end_monitor_of(sc);
  EXPECT_EQ(at_end.check(p, 0.0, 0.0, sc.track.length_mm), EndReason::completed);
  EXPECT_FALSE(at_end.check(p, 0.0, 0.0, sc.track.length_mm - 1).has_value());
}

// The HAL stream a run records is the whole of what its firmware saw: replayed through the
// firmware alone (as on a microcontroller), it gives the run's own step rates, tick by
// tick; and a stream cut short or read out of order is refused, not replayed wrong.
std::string g_replay_log;
void append_log(const char* text) { g_replay_log += text; }

TEST(HalRecording, ReplayingTheStreamGivesTheRunsOwnCommands) {
  const Scenario& sc = magnetic();
  HalRecording rec;
  const RunResult run = run_scenario(sc, &rec);
  g_replay_log.clear();
  const int ticks = fw::target::run_stream_replay(rec.words().data(), rec.words().size(), append_log, nullptr);
  ASSERT_GT(ticks, 0) << g_replay_log;
  std::vector<std::pair<float, float>> rates;
  std::istringstream in(g_replay_log);
  for (std::string t, l, r, rest; in >> t >> l >> r && std::getline(in, rest);) {
    const auto f = [](const std::string& h) {
      const uint32_t u = static_cast<uint32_t>(std::stoul(h, nullptr, 16));
      float v = 0.0f;
      std::memcpy(&v, &u, sizeof v);
      return v;
    };
    rates.emplace_back(f(l), f(r));
  }
  ASSERT_EQ(rates.size(), static_cast<std::size_t>(ticks));
  // Telemetry rows are the ticks after release, at four decimals.
  const auto& vl = *run.telemetry.column(TelemetryColumn::v_left_sps);
  const auto& vr = *run.telemetry.column(TelemetryColumn::v_right_sps);
  ASSERT_GT(vl.size(), 1000u);
  ASSERT_LE(vl.size(), rates.size());
  const std::size_t offset = rates.size() - vl.size();
  double worst = 0.0;
  for (std::size_t i = 0; i < vl.size(); ++i) {
    worst = std::max({worst, std::abs(rates[offset + i].first - vl[i]), std::abs(rates[offset + i].second - vr[i])});
  }
  EXPECT_LE(worst, 0.5e-4 + 1e-9) << "the replay's rates are the run's, to the telemetry's rounding";
  EXPECT_GT(std::abs(vl.back()) + std::abs(vl[vl.size() / 2]), 10.0) << "the robot was driving";

  // The stream ends with the last tick's reads: without its last word, that read is short.
  std::vector<uint32_t> cut(rec.words().begin(), rec.words().end() - 1);
  g_replay_log.clear();
  EXPECT_EQ(fw::target::run_stream_replay(cut.data(), cut.size(), append_log, nullptr), -1);
  EXPECT_NE(g_replay_log.find("stream out of step"), std::string::npos) << g_replay_log;
  std::vector<uint32_t> other = rec.words();
  other[1] += 1;  // another parameter layout
  g_replay_log.clear();
  EXPECT_EQ(fw::target::run_stream_replay(other.data(), other.size(), append_log, nullptr), -1);
  EXPECT_NE(g_replay_log.find("not this firmware's"), std::string::npos) << g_replay_log;
}

}  // namespace
}  // namespace magnav::sim
