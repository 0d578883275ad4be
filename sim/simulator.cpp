#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "firmware/tasks.hpp"
#include "sim/rng.hpp"

namespace magnav::sim {

namespace {

constexpr double kRadToDeg = 57.29577951308232;

// Where the chassis puts a point: `forward_mm` ahead of the axle and `lateral_mm` to the
// left at the sensors' mounting height, for the body's current pitch.
struct MountedPoint {
  Vec2 floor;          // world position of the point's footprint, mm
  double height_mm;    // above the floor
};

class Simulation;

// The firmware's view of the simulated hardware.
class SimHal : public fw::Hal {
 public:
  explicit SimHal(Simulation& sim) : sim_(sim) {}
  fw::HalStatus read_imu(fw::ImuRaw& out) override;
  fw::HalStatus read_adc(uint16_t* counts, int count) override;
  uint32_t read_digital() override { return digital_; }
  void set_step_rate(fw::Wheel w, float sps) override;
  void enable_drivers(bool enabled) override;
  uint64_t now_us() override { return static_cast<uint64_t>(now_us_); }
  void emit_telemetry(const fw::TelemetryRecord& r) override;

  int64_t now_us_ = 0;
  fw::ImuRaw imu_sample_;
  bool imu_ok_ = true;
  uint32_t digital_ = 0;

 private:
  Simulation& sim_;
};

// Ground truth captured with the IMU sample of a balance tick, for its telemetry row.
struct Truth {
  Vec2 axle, sensor;
  double heading = 0, pitch_deg = 0, e_true_mm = 0, s_mm = 0, lux = 0;
};

class Simulation {
 public:
  explicit Simulation(const Scenario& sc);
  RunResult run();

  // Called by SimHal.
  void hal_step_rate(fw::Wheel w, float sps) { stepper_[w].rate_sps = sps; }
  void hal_enable(bool on) { stepper_[0].enabled = stepper_[1].enabled = on; }
  void hal_convert(uint16_t* counts) { hall_.convert(counts); }
  void hal_telemetry(const fw::TelemetryRecord& r);

 private:
  enum class Action { capture_nav, nav_tick, capture_imu, balance_tick };
  struct Pending {
    int64_t t_us;
    Action action;
  };

  MountedPoint mounted(double forward_mm, double lateral_mm) const;
  void integrate_to(double t_s);
  void rk4_step(double dt);
  void capture_nav_sensors();
  void capture_imu_and_truth();
  void schedule_balance_job();
  void schedule_nav_job();
  double balance_exec_us();
  double nav_exec_us() const;
  void release();
  bool ended();
  void calibrate_hall();
  Vec2 active_sensor_centre() const { return mounted(sc_.robot.geometry.lookahead_mm, 0.0).floor; }

  const Scenario& sc_;
  Rng rng_;
  Rng sched_rng_;
  fw::FirmwareParams fw_params_;
  fw::RobotFirmware firmware_;
  SimHal hal_{*this};
  PlantState x_;
  StepperState stepper_[2];
  ImuModel imu_;
  HallArrayModel hall_;
  IrModuleModel ir_[2];
  double t_s_ = 0.0;          // simulated time since start
  double release_s_ = -1.0;   // < 0: still held
  bool held_ = true;
  double axle_accel_ = 0.0;
  double theta_ddot_ = 0.0;
  std::vector<Pending> pending_;
  int64_t balance_k_ = 0, nav_k_ = 0;
  int64_t core_free_us_[2] = {0, 0};
  Truth truth_;
  double track_s_ = 0.0;      // progress of the active sensor along the track
  double lost_since_s_ = -1.0, lost_at_s_ = -1.0;
  std::string end_reason_;
  RunResult result_;
  int col_[17] = {};
  int64_t last_send_us_ = -1;
};

fw::HalStatus SimHal::read_imu(fw::ImuRaw& out) {
  out = imu_sample_;
  return imu_ok_ ? fw::HalStatus::ok : fw::HalStatus::error;
}
fw::HalStatus SimHal::read_adc(uint16_t* counts, int) {
  sim_.hal_convert(counts);
  return fw::HalStatus::ok;
}
void SimHal::set_step_rate(fw::Wheel w, float sps) { sim_.hal_step_rate(w, sps); }
void SimHal::enable_drivers(bool enabled) { sim_.hal_enable(enabled); }
void SimHal::emit_telemetry(const fw::TelemetryRecord& r) { sim_.hal_telemetry(r); }

Simulation::Simulation(const Scenario& sc) : sc_(sc), rng_(sc.seed), sched_rng_(Rng(sc.seed).fork(7)) {
  fw_params_ = sc.robot.firmware;
  imu_.init(sc.robot.imu, rng_.fork(1));
  hall_.init(sc.robot.hall, sc.robot.geometry.hall_channels, rng_.fork(2));
  ir_[0].init(sc.robot.ir, rng_.fork(3));
  ir_[1].init(sc.robot.ir, rng_.fork(4));
  // The robot starts upright with its active sensor on the line, start_s_mm along it.
  const Pose2 start = track_pose_at(sc.track, sc.start_s_mm);
  track_s_ = sc.start_s_mm;
  const double back_mm = sc.robot.geometry.lookahead_mm;
  const Vec2 axle = start.position - back_mm * unit_from_heading(start.heading_rad);
  x_.x = axle.x_mm / 1000.0;
  x_.y = axle.y_mm / 1000.0;
  x_.psi = start.heading_rad;
  const char* names[] = {"t_s", "s_odom_mm", "x_mm", "y_mm", "heading_rad", "sx_mm", "sy_mm", "pitch_deg",
                         "e_est_mm", "line_state", "e_true_mm", "pitch_true_deg", "v_left_sps", "v_right_sps",
                         "lux", "line_lost", "steps_lost"};
  for (int i = 0; i < 17; ++i) col_[i] = result_.telemetry.add_column(names[i]);
}

MountedPoint Simulation::mounted(double forward_mm, double lateral_mm) const {
  const double r_mm = sc_.robot.plant.wheel_radius_m * 1000.0;
  const double z = sc_.robot.geometry.mount_height_mm - r_mm;  // below the axle: negative
  const double s = std::sin(x_.theta), c = std::cos(x_.theta);
  const double fwd = forward_mm * c + z * s;
  const Vec2 axle{x_.x * 1000.0, x_.y * 1000.0};
  MountedPoint m;
  m.floor = axle + fwd * unit_from_heading(x_.psi) + lateral_mm * left_normal(x_.psi);
  m.height_mm = r_mm - forward_mm * s + z * c;
  return m;
}

void Simulation::rk4_step(double dt) {
  const PlantParams& pp = sc_.robot.plant;
  const StepperParams& sp = sc_.robot.stepper;
  // Accelerations for the IMU as mean changes over the step: an RK stage's derivative is
  // not the motion's (with the stiff stepper spring it is biased).
  const double v0 = forward_speed_m_s(pp, x_), w0 = x_.theta_dot;
  // The STEP pulses land inside the step: each stage sees the command of its own time
  // (the staircase), its electrical lag rotated from the step start's.
  const PlantState x0 = x_;
  const double cmd0[2] = {stepper_commanded_angle_rad(sp, stepper_[0]), stepper_commanded_angle_rad(sp, stepper_[1])};
  const SinCos lag0[2] = {sincos_of(stepper_electrical_lag_rad(sp, stepper_[0], x0.alpha_l)),
                          sincos_of(stepper_electrical_lag_rad(sp, stepper_[1], x0.alpha_r))};
  const auto torque = [&](int m, double alpha, double alpha0, double alpha_dot, double t) {
    const double moved = stepper_commanded_angle_after_rad(sp, stepper_[m], t) - cmd0[m] - (alpha - alpha0);
    return stepper_torque_from_sin_lag_nm(sp, stepper_[m], sincos_rotated(lag0[m], sp.rotor_teeth * moved).s, alpha_dot);
  };
  x_ = plant_rk4_step(pp, x_, dt, [&](const PlantState& s, double t, double& tl, double& tr) {
    tl = torque(0, s.alpha_l, x0.alpha_l, s.alpha_dot_l, t);
    tr = torque(1, s.alpha_r, x0.alpha_r, s.alpha_dot_r, t);
  });
  theta_ddot_ = (x_.theta_dot - w0) / dt;
  axle_accel_ = (forward_speed_m_s(pp, x_) - v0) / dt;
}

void Simulation::integrate_to(double t_target) {
  const double h = 1.0 / sc_.physics_rate_hz;
  // Equal steps of at most h that land on the target: no sliver steps before events.
  const double gap = t_target - t_s_;
  if (gap <= 1e-12) return;
  const int n = static_cast<int>(std::ceil(gap / h - 1e-9));
  const double dt = gap / n;
  for (int k = 0; k < n; ++k) {
    if (!held_) rk4_step(dt);
    stepper_advance(stepper_[0], dt);
    stepper_advance(stepper_[1], dt);
    if (held_) {
      // Held upright by hand: the body does not move; the wheels follow their commands.
      const StepperParams& sp = sc_.robot.stepper;
      x_.alpha_l = stepper_commanded_angle_rad(sp, stepper_[0]);
      x_.alpha_r = stepper_commanded_angle_rad(sp, stepper_[1]);
      axle_accel_ = theta_ddot_ = 0.0;
    }
    t_s_ += dt;
    imu_.update({x_.theta, x_.theta_dot, theta_ddot_, axle_accel_, stepper_[0].enabled}, dt);
  }
  t_s_ = t_target;
}

double Simulation::balance_exec_us() {
  const SchedulerParams& s = sc_.robot.scheduler;
  return s.balance_exec_us + sched_rng_.uniform(-s.balance_exec_jitter_us, s.balance_exec_jitter_us);
}

double Simulation::nav_exec_us() const {
  const SchedulerParams& s = sc_.robot.scheduler;
  if (s.nav_exec_override_us > 0) return s.nav_exec_override_us;
  if (fw_params_.modality == static_cast<int32_t>(fw::Modality::ir)) return s.nav_exec_base_us + s.ir_read_us;
  return s.nav_exec_base_us + s.adc_conversion_us * fw_params_.hall.channels * fw_params_.hall.oversample;
}

void Simulation::schedule_balance_job() {
  const SchedulerParams& s = sc_.robot.scheduler;
  const int64_t period = firmware_.balance().period_us();
  const int64_t release = balance_k_ * period + static_cast<int64_t>(sched_rng_.uniform(0, s.release_jitter_us));
  int64_t start = std::max(release, core_free_us_[0]);
  if (!s.dual_core && balance_k_ % 4 == 0) {
    // Single core: navigation first, inside the same loop pass.
    const int64_t nav_end = start + static_cast<int64_t>(nav_exec_us());
    pending_.push_back({start, Action::capture_nav});
    pending_.push_back({nav_end, Action::nav_tick});
    result_.trace.spans.push_back({TaskId::navigation, 0, start, nav_end});
    start = nav_end;
  }
  const int64_t end = start + static_cast<int64_t>(balance_exec_us());
  pending_.push_back({start, Action::capture_imu});
  pending_.push_back({end, Action::balance_tick});
  result_.trace.spans.push_back({TaskId::balance, 0, start, end});
  result_.trace.balance_starts_us.push_back(start);
  core_free_us_[0] = end;
  ++balance_k_;
}

void Simulation::schedule_nav_job() {
  const SchedulerParams& s = sc_.robot.scheduler;
  const int64_t period = firmware_.navigation().period_us();
  // Core 1 starts its schedule a millisecond after core 0, as the second task created.
  const int64_t release = 1000 + nav_k_ * period + static_cast<int64_t>(sched_rng_.uniform(0, s.release_jitter_us));
  const int64_t start = std::max(release, core_free_us_[1]);
  const int64_t end = start + static_cast<int64_t>(nav_exec_us());
  pending_.push_back({start, Action::capture_nav});
  pending_.push_back({end, Action::nav_tick});
  result_.trace.spans.push_back({TaskId::navigation, 1, start, end});
  core_free_us_[1] = end;
  ++nav_k_;
}

void Simulation::capture_nav_sensors() {
  const SensorGeometry& g = sc_.robot.geometry;
  if (fw_params_.modality == static_cast<int32_t>(fw::Modality::hall)) {
    double gauss[fw::kMaxHallChannels] = {};
    for (int i = 0; i < g.hall_channels; ++i) {
      MountedPoint m = mounted(g.lookahead_mm, g.hall_positions_mm[i]);
      gauss[i] = track_strip_bz_gauss(sc_.environment.strip, sc_.track, m.floor,
                                      m.height_mm - sc_.environment.strip.thickness_mm);
    }
    hall_.set_fields(gauss);
  } else {
    uint32_t bits = 0;
    for (int i = 0; i < 2; ++i) {
      MountedPoint m = mounted(g.lookahead_mm, g.ir_positions_mm[i]);
      const double u = distance_to_centreline_mm(sc_.track, m.floor);
      if (ir_[i].update(u, sc_.track.line_width_mm, illuminance_lux(sc_.track, m.floor))) bits |= 1u << i;
    }
    hal_.digital_ = bits;
  }
}

void Simulation::capture_imu_and_truth() {
  hal_.imu_ok_ = imu_.read(hal_.imu_sample_);
  const Vec2 sensor = active_sensor_centre();
  TrackProjection pr = project_to_track_near(sc_.track, sensor, track_s_ - 2.0, track_s_ + 50.0);
  track_s_ = std::max(track_s_, pr.s_mm);
  truth_.axle = {x_.x * 1000.0, x_.y * 1000.0};
  truth_.sensor = sensor;
  truth_.heading = x_.psi;
  truth_.pitch_deg = x_.theta * kRadToDeg;
  truth_.e_true_mm = pr.lateral_mm;
  truth_.s_mm = pr.s_mm;
  truth_.lux = illuminance_lux(sc_.track, sensor);
}

void Simulation::hal_telemetry(const fw::TelemetryRecord& r) {
  if (held_) return;
  const double row[17] = {static_cast<double>(r.t_us) * 1e-6 - release_s_,
                          r.s_odom_mm,
                          truth_.axle.x_mm,
                          truth_.axle.y_mm,
                          truth_.heading,
                          truth_.sensor.x_mm,
                          truth_.sensor.y_mm,
                          r.pitch_deg,
                          r.e_est_mm,
                          static_cast<double>(r.line_state),
                          truth_.e_true_mm,
                          truth_.pitch_deg,
                          r.step_rate_sps[0],
                          r.step_rate_sps[1],
                          truth_.lux,
                          static_cast<double>(r.line_lost),
                          0.0};
  TelemetryTable& t = result_.telemetry;
  for (int i = 0; i < 17; ++i) {
    // Four decimals: far below any sensor's resolution, and a quarter of the file size.
    double v = std::round(row[i] * 1e4) / 1e4;
    t.columns[col_[i]].push_back(v == 0.0 ? 0.0 : v);
  }
  const StepperParams& sp = sc_.robot.stepper;
  t.columns[col_[16]].back() = static_cast<double>(std::abs(stepper_full_steps_lost(sp, stepper_[0], x_.alpha_l)) +
                                                   std::abs(stepper_full_steps_lost(sp, stepper_[1], x_.alpha_r)));
  // Loss as the analysis sees it: the robot's flag or the truth beyond reach, held.
  const double now = t_s_ - release_s_;
  const bool lost = r.line_lost != 0 || std::abs(truth_.e_true_mm) > sc_.end.lost_threshold_mm;
  if (!lost) {
    lost_since_s_ = -1.0;
  } else if (lost_since_s_ < 0) {
    lost_since_s_ = now;
  }
  if (lost_since_s_ >= 0 && now - lost_since_s_ >= sc_.end.lost_time_s && lost_at_s_ < 0) lost_at_s_ = now;
}

void Simulation::release() {
  held_ = false;
  release_s_ = t_s_;
  // The hand lets go with a little tilt: no two runs start exactly alike.
  x_.theta = rng_.normal(0.0, sc_.initial_pitch_sigma_deg) / kRadToDeg;
  stepper_[0].phase_steps = stepper_[1].phase_steps = 0.0;
  stepper_[0].steps = stepper_[1].steps = 0;
  x_.alpha_l = x_.alpha_r = 0.0;
}

bool Simulation::ended() {
  if (held_) {
    if (t_s_ > sc_.hold_time_max_s) end_reason_ = "never_armed";
    return !end_reason_.empty();
  }
  const double now = t_s_ - release_s_;
  const bool finite = std::isfinite(x_.theta) && std::isfinite(x_.x) && std::isfinite(x_.y);
  if (!finite || std::abs(x_.theta) * kRadToDeg > sc_.end.fall_deg) {
    end_reason_ = "fell";
  } else if (track_s_ >= sc_.track.length_mm - 1e-6) {
    end_reason_ = "completed";
  } else if (lost_at_s_ >= 0 && now - lost_at_s_ >= sc_.end.after_loss_s) {
    end_reason_ = "track_lost";
  } else if (now >= sc_.end.time_limit_s) {
    end_reason_ = "time_limit";
  }
  return !end_reason_.empty();
}

void Simulation::calibrate_hall() {
  // As on the bench: null readings with the array away from the strip, then the robot
  // is slid sideways across it at the mounting height.
  fw::HallCalibrator cal;
  const int n = sc_.robot.geometry.hall_channels;
  cal.start(n);
  const double v_per_count = fw_params_.hall.adc_full_scale_v / static_cast<double>((1 << fw_params_.hall.adc_bits) - 1);
  auto sample = [&](auto&& each) {
    uint16_t counts[fw::kMaxHallChannels];
    float volts[fw::kMaxHallChannels];
    hall_.convert(counts);
    for (int i = 0; i < n; ++i) volts[i] = static_cast<float>(counts[i] * v_per_count);
    each(volts);
  };
  double zero[fw::kMaxHallChannels] = {};
  hall_.set_fields(zero);
  for (int k = 0; k < 64; ++k) sample([&](const float* v) { cal.add_null_sample(v); });
  const double h = sc_.robot.geometry.mount_height_mm - sc_.environment.strip.thickness_mm;
  for (double u = -45.0; u <= 45.0; u += 0.5) {
    double gauss[fw::kMaxHallChannels];
    for (int i = 0; i < n; ++i) gauss[i] = strip_bz_gauss(sc_.environment.strip, sc_.robot.geometry.hall_positions_mm[i] - u, h);
    hall_.set_fields(gauss);
    for (int k = 0; k < 4; ++k) sample([&](const float* v) { cal.add_sweep_sample(v); });
  }
  result_.hall_calibrated = cal.finish(fw_params_.hall);
}

RunResult Simulation::run() {
  if (sc_.robot.calibrate_hall && fw_params_.modality == static_cast<int32_t>(fw::Modality::hall)) calibrate_hall();
  char why[200];
  if (!firmware_.init(fw_params_, hal_, why, sizeof why)) {
    result_.end_reason = std::string("firmware rejected its parameters: ") + why;
    return result_;
  }
  result_.trace.dual_core = sc_.robot.scheduler.dual_core;
  schedule_balance_job();
  if (sc_.robot.scheduler.dual_core) schedule_nav_job();
  while (true) {
    auto it = std::min_element(pending_.begin(), pending_.end(), [](const Pending& a, const Pending& b) {
      return a.t_us < b.t_us || (a.t_us == b.t_us && a.action < b.action);
    });
    const Pending ev = *it;
    pending_.erase(it);
    integrate_to(static_cast<double>(ev.t_us) * 1e-6);
    if (ended()) break;
    switch (ev.action) {
      case Action::capture_nav:
        capture_nav_sensors();
        hal_.now_us_ = ev.t_us;
        break;
      case Action::nav_tick:
        firmware_.navigation_tick();
        last_send_us_ = ev.t_us;
        result_.trace.queue.push_back({ev.t_us, true});
        if (sc_.robot.scheduler.dual_core) schedule_nav_job();
        break;
      case Action::capture_imu:
        capture_imu_and_truth();
        hal_.now_us_ = ev.t_us;
        break;
      case Action::balance_tick:
        firmware_.balance_tick();
        if (last_send_us_ >= 0) {
          result_.trace.queue.push_back({ev.t_us, false});
          last_send_us_ = -1;
        }
        if (held_ && firmware_.balance().safety_state() == fw::SafetyState::armed) release();
        schedule_balance_job();
        break;
    }
  }
  result_.end_reason = end_reason_;
  result_.release_time_s = release_s_;
  result_.duration_s = held_ ? 0.0 : t_s_ - release_s_;
  const StepperParams& sp = sc_.robot.stepper;
  result_.full_steps_lost[0] = stepper_full_steps_lost(sp, stepper_[0], x_.alpha_l);
  result_.full_steps_lost[1] = stepper_full_steps_lost(sp, stepper_[1], x_.alpha_r);
  // Keep the trace window only (the balance starts stay whole, for jitter figures).
  const int64_t w0 = static_cast<int64_t>((release_s_ + sc_.trace.start_s) * 1e6);
  const int64_t w1 = w0 + static_cast<int64_t>(sc_.trace.duration_s * 1e6);
  auto outside_span = [&](const TaskSpan& s) { return s.end_us < w0 || s.start_us > w1; };
  auto outside_event = [&](const QueueEvent& e) { return e.t_us < w0 || e.t_us > w1; };
  auto& spans = result_.trace.spans;
  spans.erase(std::remove_if(spans.begin(), spans.end(), outside_span), spans.end());
  auto& q = result_.trace.queue;
  q.erase(std::remove_if(q.begin(), q.end(), outside_event), q.end());
  const auto& starts = result_.trace.balance_starts_us;
  const double period = static_cast<double>(firmware_.balance().period_us());
  for (std::size_t i = 1; i < starts.size(); ++i) {
    result_.max_balance_period_jitter_us =
        std::max(result_.max_balance_period_jitter_us, std::abs(static_cast<double>(starts[i] - starts[i - 1]) - period));
  }
  return result_;
}

}  // namespace

RunResult run_scenario(const Scenario& scenario) {
  Simulation sim(scenario);
  return sim.run();
}

}  // namespace magnav::sim
