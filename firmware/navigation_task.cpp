#include "firmware/tasks.hpp"

namespace magnav::fw {

void NavigationTask::init(const FirmwareParams& p, Hal& hal, SteeringQueue& queue) {
  p_ = &p;
  hal_ = &hal;
  queue_ = &queue;
  hall_.configure(p.hall);
  HallParams raw = p.hall;
  raw.mode = static_cast<int32_t>(HallMode::raw);
  hall_raw_.configure(raw);
  ir_.configure(p.ir);
  route_.configure(p.route);
  PidGains g;
  g.kp = p.steering.kp_mm_s_per_mm;
  g.ki = p.steering.ki_mm_s_per_mm_s;
  const bool ir = p.modality == static_cast<int32_t>(Modality::ir);
  g.kd = ir && !p.ir.use_derivative ? 0.0f : p.steering.kd_mm_s_per_mm_per_s;
  g.d_filter_tau_s = p.steering.d_filter_tau_s;
  g.out_min = -p.steering.max_mm_s;
  g.out_max = p.steering.max_mm_s;
  steering_.set_gains(g);
  period_us_ = static_cast<uint32_t>(1e6f / p.steering.rate_hz);
}

void NavigationTask::tick() {
  const uint64_t now = hal_->now_us();
  const float dt = first_ ? static_cast<float>(period_us_) * 1e-6f : static_cast<float>(now - last_us_) * 1e-6f;
  first_ = false;
  last_us_ = now;

  LineEstimate est;
  RouteStep route;
  bool log_raw = false;  // log the printed formula's estimate instead of the steering one
  float raw_mm = 0.0f;
  int8_t line_state = 0;
  if (p_->modality == static_cast<int32_t>(Modality::hall)) {
    // Oversampling: average several conversions per channel (the slow part of the loop).
    const int32_t n = p_->hall.channels;
    float volts[kMaxHallChannels] = {};
    uint16_t counts[kMaxHallChannels] = {};
    bool ok = true;
    for (int32_t k = 0; k < p_->hall.oversample; ++k) {
      ok = hal_->read_adc(counts, n) == HalStatus::ok && ok;
      for (int32_t i = 0; i < n; ++i) volts[i] += static_cast<float>(counts[i]);
    }
    const float v_per_count = p_->hall.adc_full_scale_v / static_cast<float>((1 << p_->hall.adc_bits) - 1) /
                              static_cast<float>(p_->hall.oversample);
    for (int32_t i = 0; i < n; ++i) volts[i] *= v_per_count;
    if (route_.active()) {
      const float driven = distance_mm_ ? distance_mm_->load(std::memory_order_relaxed) : 0.0f;
      route = route_.update(hal_->read_tag(), driven);
      hall_.follow(route.branch);
    }
    est = hall_.update(volts);
    log_raw = p_->hall.logged == static_cast<int32_t>(HallLogged::raw);
    if (log_raw) raw_mm = -hall_raw_.update(volts).line_mm;
    if (!ok) est.present = false;
    line_state = est.present ? 1 : 0;
  } else {
    est = ir_.update(hal_->read_digital());
    line_state = ir_.state();
  }

  lost_s_ = est.present ? 0.0f : lost_s_ + dt;
  SteeringCommand cmd;
  cmd.t_us = now;
  cmd.e_est_mm = -est.line_mm;  // the line to the left means the robot is right of it
  cmd.e_logged_mm = log_raw ? raw_mm : cmd.e_est_mm;
  cmd.line_state = line_state;
  cmd.line_lost = lost_s_ >= p_->safety.line_lost_timeout_s ? 1 : 0;
  cmd.stop = route.stop ? 1 : 0;
  cmd.set_odometry = route.set_odometry ? 1 : 0;
  cmd.odometry_mm = route.odometry_mm;
  if (p_->steering.schedule != static_cast<int32_t>(SteeringSchedule::fixed)) {
    PidGains g = steering_.gains();
    const float speed = speed_mm_s_ ? speed_mm_s_->load(std::memory_order_relaxed) : p_->steering.schedule_speed_mm_s;
    g.kp = steering_kp(p_->steering, cmd.e_est_mm, speed);
    steering_.set_gains(g);
  }
  // Steer right (positive) when the robot is left of the line: error = e_est.
  cmd.steer_mm_s = steering_.update(0.0f, -cmd.e_est_mm, dt);
  if (cmd.line_lost) steering_.reset();
  last_ = cmd;
  if (!queue_->send(cmd)) ++dropped_;  // full: the balance task has not drained; drop the newest
}

}  // namespace magnav::fw
