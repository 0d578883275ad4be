#include "sim/simulator.hpp"

#include <cmath>
#include <cstdlib>

#include "firmware/tasks.hpp"
#include "sim/end_monitor.hpp"
#include "sim/ground_truth.hpp"
#include "sim/hal_recording.hpp"
#include "sim/line_sensors.hpp"
#include "sim/robot_physics.hpp"
#include "sim/telemetry_recorder.hpp"

namespace magnav::sim {

namespace {

// One telemetry row per balance tick up to the time limit.
std::size_t rows_up_to_time_limit(const ScenarioSpec& spec) {
  return static_cast<std::size_t>(spec.end.time_limit_s * spec.robot.firmware.balance.rate_hz) + 1;
}

// How long the navigation job runs: the estimator and PID plus the sensor reads, of which
// the ADC polling (channels x oversample conversions) dominates.
double nav_exec_us(const SchedulerParams& s, const fw::FirmwareParams& fw) {
  if (s.nav_exec_override_us > 0) return s.nav_exec_override_us;
  if (fw.modality == static_cast<int32_t>(fw::Modality::ir)) return s.nav_exec_base_us + s.ir_read_us;
  return s.nav_exec_base_us + s.adc_conversion_us * fw.hall.channels * fw.hall.oversample;
}

class Simulation;

// The firmware's view of the simulated hardware.
class SimHal : public fw::Hal {
 public:
  explicit SimHal(Simulation& sim) : sim_(sim) {}
  fw::HalStatus read_imu(fw::ImuRaw& out) override {
    out = imu_sample_;
    const fw::HalStatus status = imu_ok_ ? fw::HalStatus::ok : fw::HalStatus::error;
    if (recording_) recording_->imu(status, out);
    return status;
  }
  fw::HalStatus read_adc(uint16_t* counts, int count) override;
  uint32_t read_digital() override {
    if (recording_) recording_->digital(digital_);
    return digital_;
  }
  void set_step_rate(fw::Wheel w, float sps) override;
  void enable_drivers(bool enabled) override;
  uint64_t now_us() override { return static_cast<uint64_t>(now_us_); }
  void emit_telemetry(const fw::TelemetryRecord& r) override;
  uint32_t read_tag() override {
    const uint32_t t = tag_;
    tag_ = 0;
    return t;
  }

  int64_t now_us_ = 0;
  fw::ImuRaw imu_sample_;
  bool imu_ok_ = true;
  uint32_t digital_ = 0;
  uint32_t tag_ = 0;  // read at the last capture, not yet taken by the firmware
  HalRecording* recording_ = nullptr;

 private:
  Simulation& sim_;
};

class Simulation {
 public:
  Simulation(const Scenario& sc, HalRecording* recording);
  RunResult run();

  // Called by SimHal.
  // The firmware's commands take effect at the tick that issues them.
  void hal_step_rate(fw::Wheel w, float sps) { physics_.command_step_rate(w, sps, tick_s_); }
  void hal_enable(bool on) { physics_.command_drivers(on, tick_s_); }
  void hal_convert(uint16_t* counts) { sensors_.convert_hall(counts); }
  void hal_telemetry(const fw::TelemetryRecord& r);

 private:
  void on_event(const TimelineEvent& ev);
  void release();

  const Scenario& sc_;
  Rng rng_;
  fw::FirmwareParams fw_params_;
  fw::Modality modality_;
  fw::RobotFirmware firmware_;
  SimHal hal_{*this};
  RobotPhysics physics_;
  LineSensors sensors_;
  TagReader tags_;
  GroundTruth truth_;
  TelemetryRecorder recorder_;
  EndMonitor end_;
  double release_s_ = -1.0;  // < 0: still held
  double tick_s_ = 0.0;      // the time of the firmware tick being run
  int64_t last_send_us_ = -1;
  std::vector<float> steering_kp_;  // one a telemetry row
};

fw::HalStatus SimHal::read_adc(uint16_t* counts, int count) {
  sim_.hal_convert(counts);
  if (recording_) recording_->adc(fw::HalStatus::ok, counts, count);
  return fw::HalStatus::ok;
}
void SimHal::set_step_rate(fw::Wheel w, float sps) { sim_.hal_step_rate(w, sps); }
void SimHal::enable_drivers(bool enabled) { sim_.hal_enable(enabled); }
void SimHal::emit_telemetry(const fw::TelemetryRecord& r) { sim_.hal_telemetry(r); }

Simulation::Simulation(const Scenario& sc, HalRecording* recording)
    : sc_(sc),
      rng_(sc.spec.seed),
      fw_params_(sc.spec.robot.firmware),
      modality_(static_cast<fw::Modality>(sc.spec.robot.firmware.modality)),
      physics_(sc.spec.robot, sc.spec.environment.floor, sc.spec.physics_rate_hz,
               track_pose_at(sc.track, sc.spec.start_s_mm), rng_.fork(1), rng_.fork(11)),
      sensors_(sc.spec.robot, sc.strip, sc.layout, rng_),
      truth_(sc.track, sc.spec.robot.geometry.lookahead_mm, sc.spec.start_s_mm),
      // One row per balance tick up to the time limit (pages are touched only as filled).
      recorder_(rows_up_to_time_limit(sc.spec)),
      end_(sc.spec.end, sc.spec.hold_time_max_s, sc.track.length_mm) {
  hal_.recording_ = recording;
  steering_kp_.reserve(rows_up_to_time_limit(sc.spec));
  tags_.init(sc.spec.robot.tag_reader, sc.layout, rng_.fork(13));
}

void Simulation::hal_telemetry(const fw::TelemetryRecord& r) {
  if (physics_.held()) return;
  const Truth& truth = truth_.last();
  const double steps_lost =
      static_cast<double>(std::abs(physics_.full_steps_lost(0)) + std::abs(physics_.full_steps_lost(1)));
  // The row's own stamp for both: the monitor applies the rule on the telemetry's clock,
  // so the analysis over the written rows confirms the loss on the same row.
  const double row_s = static_cast<double>(r.t_us) * 1e-6 - release_s_;
  recorder_.record(row_s, r, truth, steps_lost);
  steering_kp_.push_back(firmware_.navigation().steering_kp_now());
  end_.observe_row(row_s, r.line_lost != 0, truth.e_true_mm);
}

void Simulation::release() {
  release_s_ = physics_.t_s();
  // The hand lets go with a little tilt: no two runs start exactly alike.
  physics_.release(rng_.normal(0.0, sc_.spec.initial_pitch_sigma_deg) / kRadToDeg);
}

RunResult Simulation::run() {
  RunResult result;
  if (sc_.spec.robot.calibrate_hall && modality_ == fw::Modality::hall)
    result.hall_calibrated = sensors_.calibrate_hall(fw_params_.hall);
  char why[200];
  if (hal_.recording_) hal_.recording_->params(fw_params_);
  if (!firmware_.init(fw_params_, hal_, why, sizeof why)) {
    result.end_reason = EndReason::firmware_rejected;
    result.end_detail = why;
    return result;
  }
  const SchedulerParams& sched = sc_.spec.robot.scheduler;
  TaskTimeline timeline(sched, nav_exec_us(sched, fw_params_), firmware_.balance().period_us(),
                        firmware_.navigation().period_us(), Rng(sc_.spec.seed).fork(7));
  timeline.reserve_for_s(sc_.spec.hold_time_max_s + sc_.spec.end.time_limit_s);
  timeline.schedule_balance_job();
  if (sched.dual_core) timeline.schedule_nav_job();
  EndReason reason = EndReason::time_limit;
  double end_s = 0.0;
  while (true) {
    const TimelineEvent ev = timeline.pop_next();
    const double ev_s = static_cast<double>(ev.t_us) * 1e-6;
    // The integration lands on the IMU captures; a tick's commands land inside a step. A
    // navigation capture inside a step whose commands are all in (its balance tick done)
    // reads the state inside it (RobotPhysics::advance_showing); one before the tick, at a
    // break in the integration.
    if (ev.action == TimelineAction::capture_nav) {
      const std::optional<int64_t> step_end_us = timeline.next_imu_capture_before_any_tick_us();
      if (step_end_us)
        physics_.advance_showing(ev_s, static_cast<double>(*step_end_us) * 1e-6);
      else
        physics_.advance_to(ev_s);
    } else if (ev.action == TimelineAction::capture_imu) {
      physics_.advance_to(ev_s);
    }
    tick_s_ = ev_s;
    if (const auto over = end_.check(physics_, ev_s, release_s_, truth_.progress_mm())) {
      reason = *over;
      end_s = ev_s;
      break;
    }
    switch (ev.action) {
      case TimelineAction::capture_nav:
        sensors_.sample(physics_, modality_);
        hal_.digital_ = sensors_.ir_bits();
        if (!sc_.layout.tags.empty()) {
          if (const uint32_t id = tags_.poll(physics_.mounted(sc_.spec.robot.tag_reader.forward_mm, 0.0).floor))
            hal_.tag_ = id;
        }
        hal_.now_us_ = ev.t_us;
        break;
      case TimelineAction::nav_tick:
        if (hal_.recording_) hal_.recording_->tick(true, static_cast<uint64_t>(hal_.now_us_));
        firmware_.navigation_tick();
        last_send_us_ = ev.t_us;
        timeline.note_queue_event(ev.t_us, true);
        if (sched.dual_core) timeline.schedule_nav_job();
        break;
      case TimelineAction::capture_imu:
        hal_.imu_ok_ = physics_.imu().read(hal_.imu_sample_);
        truth_.capture(physics_);
        hal_.now_us_ = ev.t_us;
        break;
      case TimelineAction::balance_tick:
        if (hal_.recording_) hal_.recording_->tick(false, static_cast<uint64_t>(hal_.now_us_));
        firmware_.balance_tick();
        if (last_send_us_ >= 0) {
          timeline.note_queue_event(ev.t_us, false);
          last_send_us_ = -1;
        }
        if (physics_.held() && firmware_.balance().safety_state() == fw::SafetyState::armed) {
          physics_.advance_to(ev_s);  // let go at the tick that armed
          release();
        }
        timeline.schedule_balance_job();
        break;
    }
  }
  result.end_reason = reason;
  result.route_entries_done = firmware_.navigation().route().next_entry();
  result.tag_passes = tags_.passes();
  result.tag_reads_missed = tags_.missed();
  result.release_time_s = release_s_;
  result.duration_s = physics_.held() ? 0.0 : end_s - release_s_;
  result.full_steps_lost[0] = physics_.full_steps_lost(0);
  result.full_steps_lost[1] = physics_.full_steps_lost(1);
  result.telemetry = recorder_.take();
  result.steering_kp = std::move(steering_kp_);
  // Keep the trace window only (the balance starts stay whole, for jitter figures).
  result.max_balance_period_jitter_us = timeline.max_balance_period_jitter_us();
  const int64_t w0 = static_cast<int64_t>((release_s_ + sc_.spec.trace.start_s) * 1e6);
  const int64_t w1 = w0 + static_cast<int64_t>(sc_.spec.trace.duration_s * 1e6);
  result.trace = timeline.take_trace(w0, w1);
  return result;
}

}  // namespace

RunResult run_scenario(const Scenario& scenario, HalRecording* recording) {
  Simulation sim(scenario, recording);
  return sim.run();
}

}  // namespace magnav::sim
