// The two FreeRTOS tasks of the paper, as plain classes whose tick() is one loop pass:
//  - BalanceTask (core 0, 200 Hz): IMU -> complementary filter -> speed/balance cascade
//    -> mixer -> step rates, plus safety and telemetry.
//  - NavigationTask (core 1, 50 Hz): ADC polling of the Hall array (or the IR inputs)
//    -> line estimate -> steering PID -> a SteeringCommand on the queue.
// Nothing here allocates; both run unchanged in the simulator.
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/balance_controller.hpp"
#include "firmware/complementary_filter.hpp"
#include "firmware/filters.hpp"
#include "firmware/gyro_calibration.hpp"
#include "firmware/hal.hpp"
#include "firmware/hall_estimator.hpp"
#include "firmware/ir_estimator.hpp"
#include "firmware/mixer.hpp"
#include "firmware/params.hpp"
#include "firmware/pid.hpp"
#include "firmware/route.hpp"
#include "firmware/safety.hpp"
#include "firmware/spsc_queue.hpp"

namespace magnav::fw {

struct SteeringCommand {
  uint64_t t_us = 0;
  float steer_mm_s = 0.0f;
  float e_est_mm = 0.0f;     // robot's lateral offset from the line, +left
  float e_logged_mm = 0.0f;  // what the telemetry logs as e_est_mm (HallParams::logged)
  int8_t line_state = 0;
  uint8_t line_lost = 0;     // lost for longer than the timeout: brake to a standstill
  uint8_t stop = 0;          // the route is done: brake to a standstill
  uint8_t set_odometry = 0;  // a route tag was read: the distance driven is odometry_mm
  float odometry_mm = 0.0f;
};

using SteeringQueue = SpscQueue<SteeringCommand, 4>;

class NavigationTask {
 public:
  void init(const FirmwareParams& p, Hal& hal, SteeringQueue& queue);
  // The distance driven, as the balance task's odometry has it (for the route's missed
  // tags); without it a route acts on tags read only.
  void read_distance_from(const std::atomic<float>* distance_mm) { distance_mm_ = distance_mm; }
  // The forward speed measured (for steering.schedule = speed); without it, the schedule's
  // reference speed.
  void read_speed_from(const std::atomic<float>* speed_mm_s) { speed_mm_s_ = speed_mm_s; }
  // The proportional gain the last tick steered with.
  float steering_kp_now() const { return steering_.gains().kp; }
  void tick();
  const SteeringCommand& last_command() const { return last_; }
  const RouteFollower& route() const { return route_; }
  uint32_t period_us() const { return period_us_; }

 private:
  const FirmwareParams* p_ = nullptr;
  Hal* hal_ = nullptr;
  SteeringQueue* queue_ = nullptr;
  HallEstimator hall_;
  HallEstimator hall_raw_;  // the printed formula, for the log when HallParams::logged says so
  IrEstimator ir_;
  RouteFollower route_;
  const std::atomic<float>* distance_mm_ = nullptr;
  const std::atomic<float>* speed_mm_s_ = nullptr;
  Pid steering_;
  SteeringCommand last_;
  uint64_t last_us_ = 0;
  bool first_ = true;
  float lost_s_ = 0.0f;
  uint32_t period_us_ = 20000;
  uint32_t dropped_ = 0;
};

class BalanceTask {
 public:
  void init(const FirmwareParams& p, Hal& hal, SteeringQueue& queue);
  // Where each tick's distance driven is published for the navigation task (the two run on
  // separate cores: a lock-free 32-bit atomic).
  void publish_distance_to(std::atomic<float>* distance_mm) { distance_out_ = distance_mm; }
  // And its ground-speed estimate, for the navigation task's speed-scheduled steering.
  void publish_speed_to(std::atomic<float>* speed_mm_s) { speed_out_ = speed_mm_s; }
  void tick();
  SafetyState safety_state() const { return safety_.state(); }
  float pitch_deg() const { return filter_.pitch_deg(); }
  float gyro_bias_dps() const { return bias_.bias_dps(); }
  float steering_mm_s() const { return steer_.value(); }
  float speed_command_mm_s() const { return v_cmd_.value(); }
  const StepOdometry& odometry() const { return odometry_; }
  const GyroCalibrator& calibrator() const { return calibrator_; }
  uint32_t period_us() const { return period_us_; }

 private:
  // One IMU read, scaled, and the tilt its accelerometer gives (the axle's commanded
  // acceleration taken out).
  struct ImuSample {
    bool ok = false;
    float ax_g = 0, az_g = 0, gy_dps = 0, tilt_deg = 0;
  };
  ImuSample read_imu() const;
  bool receive_steering(uint64_t now);  // true when a command came
  void estimate_pitch(const ImuSample& imu, float dt);
  void update_steering(bool got, uint64_t now, float dt);
  StepRates balance_and_drive(float dt);
  void emit_telemetry(uint64_t now, const StepRates& rates, bool armed);

  const FirmwareParams* p_ = nullptr;
  Hal* hal_ = nullptr;
  SteeringQueue* queue_ = nullptr;
  GyroCalibrator calibrator_;
  float level_trim_deg_ = 0.0f;  // estimation.level_at_start: the tilt read while held upright
  GyroBiasTracker bias_;
  ComplementaryFilter filter_;
  BalanceController balance_;
  SafetyMonitor safety_;
  StepOdometry odometry_;
  std::atomic<float>* distance_out_ = nullptr;
  std::atomic<float>* speed_out_ = nullptr;
  SteeringCommand latest_;
  uint64_t last_us_ = 0;
  uint64_t last_cmd_us_ = 0;
  bool first_ = true;
  bool was_armed_ = false;
  DecayingHold steer_;       // mm/s of differential wheel speed
  SlewRateLimiter v_cmd_;    // the speed command, mm/s
  LowPassFilter speed_est_;  // the ground speed, mm/s
  float rate_dps_ = 0.0f;
  uint32_t period_us_ = 5000;
};

// Both tasks and the queue between them: what app_main() would create.
class RobotFirmware {
 public:
  // Validates the parameters first; on failure writes why and returns false.
  bool init(const FirmwareParams& p, Hal& hal, char* why, unsigned why_size);
  void balance_tick() { balance_.tick(); }
  void navigation_tick() { navigation_.tick(); }
  const BalanceTask& balance() const { return balance_; }
  const NavigationTask& navigation() const { return navigation_; }
  const FirmwareParams& params() const { return params_; }

 private:
  FirmwareParams params_;
  SteeringQueue queue_;
  std::atomic<float> distance_mm_{0.0f};
  std::atomic<float> speed_mm_s_{0.0f};
  BalanceTask balance_;
  NavigationTask navigation_;
};

}  // namespace magnav::fw
