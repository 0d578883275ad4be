#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "firmware/complementary_filter.hpp"
#include "firmware/filters.hpp"
#include "firmware/gyro_calibration.hpp"
#include "firmware/mixer.hpp"
#include "firmware/params.hpp"
#include "firmware/pid.hpp"

namespace magnav::fw {
namespace {

constexpr double kPi = 3.14159265358979;

// A known pitch trajectory seen through a biased, noisy gyro and an accelerometer shaken
// by stepper vibration: 0.05 g rms, what is left after the MPU6050's 44 Hz DLPF.
TEST(ComplementaryFilter, TracksAKnownPitchWithCalibratedBias) {
  const float dt = 0.005f, bias = 2.0f;
  std::mt19937 rng(11);
  std::normal_distribution<float> gyro_noise(0.0f, 0.05f * std::sqrt(100.0f));  // 0.005 dps/rtHz at 200 Hz
  std::normal_distribution<float> vib(0.0f, 0.05f);
  GyroCalibrator cal;
  cal.configure({});
  for (;;) {
    // Drawn one by one: the order in which a call's arguments are evaluated is unspecified
    // (GCC goes right to left, clang left to right), and the draws must not depend on it.
    const float az = 1.0f + vib(rng) * 0.05f;
    const float ax = vib(rng) * 0.05f;
    const float gyro_dps = bias + gyro_noise(rng);
    if (cal.add(gyro_dps, ax, az)) break;
  }
  EXPECT_NEAR(cal.bias_dps(), bias, 0.05f);
  EXPECT_NEAR(cal.held_tilt_deg(), 0.0f, 0.05f) << "held level, the accelerometer reads no tilt";

  ComplementaryFilter f;
  EXPECT_NEAR(ComplementaryFilter::alpha(1.0f, dt), 1.0f / 1.005f, 1e-6f);
  double worst = 0.0;
  for (int i = 0; i < 4000; ++i) {
    double t = i * static_cast<double>(dt);
    double theta = 5.0 * std::sin(2 * kPi * 0.5 * t) + 2.0 * std::sin(2 * kPi * 2.0 * t);
    double rate = 5.0 * 2 * kPi * 0.5 * std::cos(2 * kPi * 0.5 * t) + 2.0 * 2 * kPi * 2.0 * std::cos(2 * kPi * 2.0 * t);
    double r = theta * kPi / 180;
    float ax = static_cast<float>(-std::sin(r)) + vib(rng), az = static_cast<float>(std::cos(r)) + vib(rng) * 0.3f;
    float est = f.update(static_cast<float>(rate) + bias + gyro_noise(rng) - cal.bias_dps(),
                         static_cast<float>(std::atan2(-ax, az) * 180 / kPi), dt, 1.0f);
    if (t > 2.0) worst = std::max(worst, std::abs(est - theta));
  }
  // The stated bound: half a degree.
  EXPECT_LT(worst, 0.5);
}

TEST(ComplementaryFilter, UncorrectedBiasGivesBiasTimesTau) {
  ComplementaryFilter f;
  for (int i = 0; i < 4000; ++i) f.update(1.5f, 0.0f, 0.005f, 1.0f);
  EXPECT_NEAR(f.pitch_deg(), 1.5f * 1.0f, 0.02f);
}

TEST(GyroCalibration, RestartsWhenMovedAndStillConverges) {
  GyroCalibrator cal;
  cal.configure({.samples = 100, .still_gyro_dps = 2.0f, .still_accel_g = 0.05f});
  for (int i = 0; i < 50; ++i) cal.add(1.0f, 0.0f, 1.0f);
  cal.add(30.0f, 0.0f, 1.0f);  // bumped
  EXPECT_FALSE(cal.done());
  EXPECT_EQ(cal.restarts(), 1);
  int n = 0;
  while (!cal.add(1.0f, 0.0f, 1.0f)) ++n;
  EXPECT_GE(n, 98);  // a fresh window, not the old one
  EXPECT_NEAR(cal.bias_dps(), 1.0f, 1e-4f);
}

TEST(GyroBiasTracker, ConvergesToTheDrift) {
  GyroBiasTracker t;
  t.configure(10.0f);
  t.reset(0.0f);
  for (int i = 0; i < 200 * 50; ++i) t.update(0.8f, 0.005f);  // 5 time constants
  EXPECT_NEAR(t.bias_dps(), 0.8f, 0.8f * 0.01f);
}

TEST(Pid, IntegralStopsGrowingUnderSaturationAndRecoversFast) {
  Pid pid({.kp = 1.0f, .ki = 5.0f, .kd = 0.0f, .d_filter_tau_s = 0.0f, .out_min = -10.0f, .out_max = 10.0f});
  const float dt = 0.01f;
  for (int i = 0; i < 100; ++i) pid.update(100.0f, 0.0f, dt);  // error 100: P alone saturates
  float after_1s = pid.integral();
  for (int i = 0; i < 900; ++i) pid.update(100.0f, 0.0f, dt);
  EXPECT_FLOAT_EQ(pid.integral(), after_1s);
  EXPECT_LE(pid.integral(), 10.0f);
  EXPECT_FLOAT_EQ(pid.last_output(), 10.0f);
  // Error reverses: the output must leave +saturation at once, not unwind for seconds.
  int ticks = 0;
  while (pid.update(-1.0f, 0.0f, dt) > 0.0f && ticks < 1000) ++ticks;
  EXPECT_LT(static_cast<float>(ticks) * dt, 0.1f);
}

TEST(Pid, NoDerivativeKickOnSetpointSteps) {
  Pid pid({.kp = 2.0f, .ki = 0.0f, .kd = 5.0f, .d_filter_tau_s = 0.0f, .out_min = -1e6f, .out_max = 1e6f});
  pid.update(0.0f, 0.0f, 0.01f);
  float out = pid.update(10.0f, 0.0f, 0.01f);
  EXPECT_FLOAT_EQ(out, 20.0f);  // kp * 10, no kd * 10 / 0.01
  // A measurement step does produce the derivative.
  out = pid.update(10.0f, 1.0f, 0.01f);
  EXPECT_FLOAT_EQ(out, 2.0f * 9.0f - 5.0f * 100.0f);
  pid.reset();
  EXPECT_FLOAT_EQ(pid.integral(), 0.0f);
}

TEST(Pid, DerivativeFilterSmoothsAStep) {
  Pid pid({.kp = 0.0f, .ki = 0.0f, .kd = 1.0f, .d_filter_tau_s = 0.05f, .out_min = -1e6f, .out_max = 1e6f});
  pid.update(0.0f, 0.0f, 0.01f);
  float first = pid.update(0.0f, -1.0f, 0.01f);
  EXPECT_NEAR(first, 100.0f * 0.01f / 0.06f, 1e-3f);  // a fraction of the raw 100
}

TEST(Mixer, PositiveSteeringTurnsClockwiseAndRatesClamp) {
  FirmwareParams p;
  StepRates r = mix_to_step_rates(100.0f, 20.0f, p);
  EXPECT_GT(r.left_sps, r.right_sps);
  const float k = 3200.0f / (2.0f * 3.14159265f * 42.0f);
  EXPECT_NEAR(steps_per_mm(p), k, 1e-3f);
  EXPECT_NEAR(r.left_sps, 120.0f * k, 1e-2f);
  EXPECT_NEAR(r.right_sps, 80.0f * k, 1e-2f);
  // Yaw rate from the difference: (v_right - v_left) / track width < 0 is clockwise.
  StepOdometry odo;
  odo.configure(p);
  odo.update(r, 1.0f);
  EXPECT_LT(odo.heading_rad(), 0.0f);
  EXPECT_NEAR(odo.distance_mm(), 100.0f, 1e-3f);
  EXPECT_NEAR(odo.heading_rad(), -40.0f / 180.0f, 1e-4f);
  r = mix_to_step_rates(5000.0f, 0.0f, p);
  EXPECT_FLOAT_EQ(r.left_sps, p.motor.max_step_rate_sps);
  r = mix_to_step_rates(-5000.0f, 0.0f, p);
  EXPECT_FLOAT_EQ(r.right_sps, -p.motor.max_step_rate_sps);
  p.motor.microsteps = 8;  // microstep-aware: half the steps per mm
  EXPECT_NEAR(steps_per_mm(p), k / 2, 1e-3f);
}

TEST(SteeringSchedule, GainRisesWithErrorAndSaturatesSymmetrically) {
  SteeringParams s;
  s.kp_mm_s_per_mm = 6.0f;
  s.kp_far_mm_s_per_mm = 18.0f;
  s.schedule_error_mm = 10.0f;
  EXPECT_FLOAT_EQ(steering_kp(s, 30.0f, 400.0f), 6.0f);  // fixed: the schedule is off
  s.schedule = static_cast<int32_t>(SteeringSchedule::error);
  EXPECT_FLOAT_EQ(steering_kp(s, 0.0f, 400.0f), 6.0f);
  EXPECT_FLOAT_EQ(steering_kp(s, 5.0f, 400.0f), 12.0f);
  EXPECT_FLOAT_EQ(steering_kp(s, -5.0f, 400.0f), 12.0f);
  EXPECT_FLOAT_EQ(steering_kp(s, 10.0f, 400.0f), 18.0f);
  EXPECT_FLOAT_EQ(steering_kp(s, -40.0f, 400.0f), 18.0f);
  // The command kp(e)*e stays monotonic in e while kp_far >= kp / 2.
  float prev = -1e9f;
  for (float e = -30.0f; e <= 30.0f; e += 0.25f) {
    const float u = steering_kp(s, e, 400.0f) * e;
    EXPECT_GT(u, prev);
    prev = u;
  }
}

// On speed, kp follows the measured speed from the reference speed, kd is left alone, and
// the scale stays within its bounds whatever the estimate (standing, reversing, racing).
TEST(SteeringSchedule, SpeedScheduledGainFollowsTheMeasuredSpeedWithinItsBounds) {
  SteeringParams s;
  s.kp_mm_s_per_mm = 20.0f;
  s.schedule_speed_mm_s = 100.0f;
  s.speed_scale_min = 0.5f;
  s.speed_scale_max = 2.0f;
  EXPECT_FLOAT_EQ(steering_kp(s, 3.0f, 150.0f), 20.0f);  // fixed: the schedule is off
  s.schedule = static_cast<int32_t>(SteeringSchedule::speed);
  EXPECT_FLOAT_EQ(steering_kp(s, 3.0f, 100.0f), 20.0f);
  EXPECT_FLOAT_EQ(steering_kp(s, 3.0f, 150.0f), 30.0f);
  EXPECT_FLOAT_EQ(steering_kp(s, -30.0f, 150.0f), 30.0f) << "the error does not enter";
  EXPECT_FLOAT_EQ(steering_kp(s, 3.0f, -150.0f), 30.0f) << "backing up: the speed's size";
  EXPECT_FLOAT_EQ(steering_kp(s, 3.0f, 0.0f), 10.0f) << "the lower bound";
  EXPECT_FLOAT_EQ(steering_kp(s, 3.0f, 900.0f), 40.0f) << "the upper bound";
}

// A board mounted tilted reads that tilt while the robot is held upright: the calibrator's
// mean tilt is what level_at_start trims out.
TEST(GyroCalibration, TheTiltReadWhileHeldIsTheBoardsMountingTilt) {
  for (float tilt : {2.0f, -1.5f, 0.0f}) {
    GyroCalibrator cal;
    cal.configure({});
    const float r = tilt * 3.14159265f / 180.0f;
    std::mt19937 rng(3);
    std::normal_distribution<float> vib(0.0f, 0.002f);
    while (!cal.add(0.5f, -std::sin(r) + vib(rng), std::cos(r) + vib(rng))) {
    }
    EXPECT_NEAR(cal.held_tilt_deg(), tilt, 0.01f);
  }
}

}  // namespace
}  // namespace magnav::fw

// The balance task's signal blocks (firmware/filters.hpp), for random rates, targets and
// tick lengths: the limiter never moves more than rate x dt a tick and lands on its target;
// the low-pass follows a step as 1 - exp(-t / tau) does (to the first order in dt / tau) and
// passes its input through at tau 0; the hold halves in tau ln 2.
TEST(FirmwareFilters, SlewLowPassAndDecayKeepTheirDefinitions) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int trial = 0; trial < 50; ++trial) {
    const float rate = 50.0f + 950.0f * u(rng), target = -400.0f + 800.0f * u(rng), dt = 0.001f + 0.009f * u(rng);
    magnav::fw::SlewRateLimiter slew;
    float last = 0.0f;
    const int ticks = static_cast<int>(std::fabs(target) / (rate * dt)) + 3;  // enough to arrive
    for (int k = 0; k < ticks; ++k) {
      const float v = slew.update(target, rate, dt);
      EXPECT_LE(std::fabs(v - last), rate * dt + 1e-4f) << trial;  // + the rounding of values near 400
      last = v;
    }
    EXPECT_EQ(slew.value(), target) << "reached and held";

    const float tau = 0.05f + 0.5f * u(rng);
    magnav::fw::LowPassFilter lp;
    const int n = static_cast<int>(tau / 0.0005f);
    for (int k = 0; k < n; ++k) lp.update(1.0f, tau, 0.0005f);
    EXPECT_NEAR(lp.value(), 1.0f - std::exp(-1.0f), 0.01f) << "one time constant in";
    magnav::fw::LowPassFilter through;
    EXPECT_EQ(through.update(target, 0.0f, dt), target);

    magnav::fw::DecayingHold hold;
    hold.set(target);
    const int halves = 200;
    const float step = tau * std::log(2.0f) / halves;
    for (int k = 0; k < halves; ++k) hold.decay(tau, step);
    EXPECT_NEAR(hold.value(), target / 2, std::fabs(target) * 1e-4f);
  }
}
