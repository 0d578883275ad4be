#include "firmware/tasks.hpp"

#include <cmath>

#include "firmware/atan2.hpp"

namespace magnav::fw {

namespace {
float absf(float v) { return v < 0.0f ? -v : v; }
// 1 g in mm/s^2: the unit the accelerometer reads, taken as 9.81 m/s^2 (as the simulator's
// plant takes gravity).
constexpr float kMmS2PerG = 9810.0f;
}  // namespace

void BalanceTask::init(const FirmwareParams& p, Hal& hal, SteeringQueue& queue) {
  p_ = &p;
  hal_ = &hal;
  queue_ = &queue;
  period_us_ = static_cast<uint32_t>(1e6f / p.balance.rate_hz);
  calibrator_.configure(
      {p.estimation.calib_samples, p.estimation.calib_still_gyro_dps, p.estimation.calib_still_accel_g});
  level_trim_deg_ = 0.0f;
  bias_.configure(p.estimation.bias_track_tau_s);
  balance_.configure(p.balance);
  safety_.configure(p.safety, p.imu.fail_ticks);
  odometry_.configure(p);
  hal.enable_drivers(false);
}

// One balance period: read the IMU, take the navigation task's newest command, estimate
// the pitch (or calibrate), steer, balance and drive, log.
void BalanceTask::tick() {
  const uint64_t now = hal_->now_us();
  const float dt = first_ ? static_cast<float>(period_us_) * 1e-6f : static_cast<float>(now - last_us_) * 1e-6f;
  first_ = false;
  last_us_ = now;
  const ImuSample imu = read_imu();
  const bool got = receive_steering(now);
  estimate_pitch(imu, dt);
  update_steering(got, now, dt);
  const StepRates rates = balance_and_drive(dt);
  const bool armed = safety_.armed();
  if (armed != was_armed_) hal_->enable_drivers(armed);
  was_armed_ = armed;
  hal_->set_step_rate(kLeft, rates.left_sps);
  hal_->set_step_rate(kRight, rates.right_sps);
  odometry_.update(rates, dt);
  if (distance_out_) distance_out_->store(odometry_.distance_mm(), std::memory_order_relaxed);
  if (speed_out_) speed_out_->store(speed_est_.value(), std::memory_order_relaxed);
  emit_telemetry(now, rates, armed);
}

BalanceTask::ImuSample BalanceTask::read_imu() const {
  const FirmwareParams& p = *p_;
  ImuRaw raw;
  ImuSample s;
  s.ok = hal_->read_imu(raw) == HalStatus::ok;
  // Driving toward the robot's other end turns the frame 180 degrees about z: x and y flip.
  s.ax_g = p.imu.axis_sign * static_cast<float>(raw.ax) / p.imu.accel_lsb_per_g;
  s.az_g = static_cast<float>(raw.az) / p.imu.accel_lsb_per_g;
  s.gy_dps = p.imu.axis_sign * static_cast<float>(raw.gy) / p.imu.gyro_lsb_per_dps;
  // The axle's own acceleration is known (we command it): take it out of the tilt reading.
  const float ax_tilt_g = s.ax_g - p.estimation.accel_compensation * balance_.accel_mm_s2() / kMmS2PerG;
  s.tilt_deg = atan2_rad(-ax_tilt_g, s.az_g) * kRadToDegF;
  return s;
}

bool BalanceTask::receive_steering(uint64_t now) {
  // Messages from the navigation task: keep only the newest.
  SteeringCommand cmd;
  bool got = false;
  while (queue_->receive(cmd)) {
    got = true;
    if (cmd.set_odometry) odometry_.set_distance_mm(cmd.odometry_mm);  // a route tag read: absolute
  }
  if (got) {
    latest_ = cmd;
    last_cmd_us_ = now;
  }
  return got;
}

void BalanceTask::estimate_pitch(const ImuSample& imu, float dt) {
  const FirmwareParams& p = *p_;
  if (safety_.state() == SafetyState::calibrating) {
    if (imu.ok && calibrator_.add(imu.gy_dps, imu.ax_g, imu.az_g)) {
      bias_.reset(calibrator_.bias_dps());
      // Held upright while it calibrated: what the accelerometer read as tilt is the board's.
      if (p.estimation.level_at_start) level_trim_deg_ = calibrator_.held_tilt_deg();
      filter_.reset(imu.tilt_deg - level_trim_deg_);
      safety_.calibration_done();
    }
    return;
  }
  if (imu.ok) {
    rate_dps_ = imu.gy_dps - bias_.bias_dps();
    const float tau = safety_.armed() ? p.estimation.filter_tau_s : p.estimation.disarmed_tau_s;
    filter_.update(rate_dps_, imu.tilt_deg - level_trim_deg_, dt, tau);
    if (safety_.armed() && absf(rate_dps_) < p.estimation.bias_track_max_rate_dps) bias_.update(imu.gy_dps, dt);
  }
  safety_.update(imu.ok, filter_.pitch_deg(), dt);
}

void BalanceTask::update_steering(bool got, uint64_t now, float dt) {
  const FirmwareParams& p = *p_;
  // The newest command, decaying to zero when the navigation task goes quiet.
  const bool stale = static_cast<float>(now - last_cmd_us_) * 1e-6f > p.safety.steer_timeout_s;
  // Parked at the route's end (stopped, the speed ramped to zero): no steering either,
  // which standing still would only turn in place.
  const bool parked = latest_.stop != 0 && v_cmd_.value() == 0.0f;
  if (got) {
    steer_.set(latest_.line_lost || parked ? 0.0f : latest_.steer_mm_s);
  } else if (stale) {
    steer_.decay(p.safety.steer_decay_tau_s, dt);
  }
}

StepRates BalanceTask::balance_and_drive(float dt) {
  const FirmwareParams& p = *p_;
  StepRates rates;
  if (!safety_.armed()) {
    balance_.reset();
    return rates;
  }
  if (!was_armed_) {
    balance_.reset();
    v_cmd_.reset(0.0f);
    speed_est_.reset(0.0f);
  }
  // The speed command ramps to the cruise speed (or to zero to brake) at the cruise
  // acceleration.
  const bool brake = latest_.line_lost != 0 || latest_.stop != 0;
  const bool stepped = p.balance.cruise_step_at_mm > 0.0f && odometry_.distance_mm() >= p.balance.cruise_step_at_mm;
  const float cruise = stepped ? p.balance.cruise_step_speed_mm_s : p.balance.cruise_speed_mm_s;
  v_cmd_.update(brake ? 0.0f : cruise, p.balance.cruise_accel_mm_s2, dt);
  // Ground speed = wheel rim speed relative to the body + the body's own rotation.
  const float ground = balance_.wheel_speed_mm_s() + p.geometry.wheel_radius_mm * rate_dps_ * kDegToRadF;
  speed_est_.update(ground, p.balance.speed_filter_tau_s, dt);
  const float common = balance_.update(filter_.pitch_deg(), rate_dps_, v_cmd_.value(), speed_est_.value(), dt);
  return mix_to_step_rates(common, steer_.value(), p);
}

void BalanceTask::emit_telemetry(uint64_t now, const StepRates& rates, bool armed) {
  TelemetryRecord rec;
  rec.t_us = now;
  rec.s_odom_mm = odometry_.distance_mm();
  rec.pitch_deg = filter_.pitch_deg();
  rec.pitch_rate_dps = rate_dps_;
  rec.e_est_mm = latest_.e_logged_mm;
  rec.line_state = latest_.line_state;
  rec.line_lost = latest_.line_lost;
  rec.armed = armed ? 1 : 0;
  rec.step_rate_sps[0] = rates.left_sps;
  rec.step_rate_sps[1] = rates.right_sps;
  rec.steer_mm_s = steer_.value();
  hal_->emit_telemetry(rec);
}

bool RobotFirmware::init(const FirmwareParams& p, Hal& hal, char* why, unsigned why_size) {
  if (!validate_params(p, why, why_size)) return false;
  params_ = p;
  balance_.init(params_, hal, queue_);
  navigation_.init(params_, hal, queue_);
  balance_.publish_distance_to(&distance_mm_);
  navigation_.read_distance_from(&distance_mm_);
  balance_.publish_speed_to(&speed_mm_s_);
  navigation_.read_speed_from(&speed_mm_s_);
  return true;
}

}  // namespace magnav::fw
