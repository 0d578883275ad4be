#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "firmware/params_json.hpp"
#include "firmware/tasks.hpp"
#include "firmware/text.hpp"
#include "tests/support/fake_hal.hpp"

namespace magnav::fw {
namespace {

TEST(SpscQueue, FifoOverflowAndEmpty) {
  SpscQueue<int, 4> q;
  int out = 0;
  EXPECT_FALSE(q.receive(out));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.send(i));
  EXPECT_FALSE(q.send(99));  // full: refused, nothing overwritten
  EXPECT_EQ(q.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.receive(out));
    EXPECT_EQ(out, i);
  }
  EXPECT_FALSE(q.receive(out));
  EXPECT_EQ(out, 3);
  // Wraps around the ring many times.
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(q.send(i));
    ASSERT_TRUE(q.receive(out));
    EXPECT_EQ(out, i);
  }
}

class FirmwareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char why[160];
    ASSERT_TRUE(fw.init(params, hal, why, sizeof why)) << why;
  }
  // Advances time and runs the balance task (and the navigation task every 4th tick).
  void run_ticks(int n, bool navigation = true) {
    for (int i = 0; i < n; ++i) {
      if (navigation && tick_ % 4 == 0) fw.navigation_tick();
      fw.balance_tick();
      hal.t_us += 5000;
      ++tick_;
    }
  }
  void calibrate_and_arm() {
    hal.set_pitch(0.0, 0.0, 1.0);
    run_ticks(params.estimation.calib_samples + 1);
    run_ticks(static_cast<int>(params.safety.rearm_time_s * 200) + 2);
    ASSERT_EQ(fw.balance().safety_state(), SafetyState::armed);
  }
  FirmwareParams params;
  test::FakeHal hal;
  RobotFirmware fw;
  int tick_ = 0;
};

TEST_F(FirmwareTest, CalibratesThenArmsWithDriversOn) {
  hal.set_pitch(0.0, 0.0, 1.0);
  run_ticks(50);
  EXPECT_EQ(fw.balance().safety_state(), SafetyState::calibrating);
  EXPECT_FALSE(hal.drivers);
  EXPECT_FLOAT_EQ(hal.step_rate[0], 0.0f);
  calibrate_and_arm();
  EXPECT_TRUE(hal.drivers);
  EXPECT_NEAR(fw.balance().gyro_bias_dps(), 131.0 / 131.0, 0.01);
}

TEST_F(FirmwareTest, FallDisarmsAndRearmsOnlyAfterAnUprightHold) {
  calibrate_and_arm();
  hal.set_pitch(60.0, 0.0, 1.0);
  run_ticks(400);  // the filter needs time to follow a static 60 degrees
  EXPECT_EQ(fw.balance().safety_state(), SafetyState::fallen);
  EXPECT_FALSE(hal.drivers);
  EXPECT_FLOAT_EQ(hal.step_rate[0], 0.0f);
  EXPECT_FLOAT_EQ(hal.step_rate[1], 0.0f);
  hal.set_pitch(0.0, 0.0, 1.0);
  run_ticks(300);  // back near upright (the filter settles), then the hold
  EXPECT_EQ(fw.balance().safety_state(), SafetyState::armed);
  EXPECT_TRUE(hal.drivers);
}

TEST_F(FirmwareTest, ImuFailureTurnsTheDriversOff) {
  calibrate_and_arm();
  hal.imu_fails = true;
  run_ticks(params.imu.fail_ticks - 1);
  EXPECT_TRUE(hal.drivers);  // one glitch is not a fault
  run_ticks(1);
  EXPECT_EQ(fw.balance().safety_state(), SafetyState::imu_fault);
  EXPECT_FALSE(hal.drivers);
}

TEST_F(FirmwareTest, LeaningForwardDrivesTheWheelsForward) {
  calibrate_and_arm();
  hal.set_pitch(2.0, 0.0, 1.0);
  run_ticks(40);
  EXPECT_GT(hal.step_rate[0], 0.0f);
  EXPECT_GT(hal.step_rate[1], 0.0f);
}

TEST_F(FirmwareTest, StaleSteeringDecaysToZero) {
  calibrate_and_arm();
  // The line under the left sensors: the robot is right of it and steers left (< 0).
  for (int i = 0; i < 5; ++i) hal.adc[i] = static_cast<uint16_t>(1.65 / 3.3 * 4095);
  hal.adc[0] = hal.adc[1] = static_cast<uint16_t>(1.95 / 3.3 * 4095);
  run_ticks(40);
  const float steering = fw.balance().steering_mm_s();
  ASSERT_LT(steering, -10.0f);
  // The navigation task goes quiet: the last command holds until the timeout ...
  const int hold = static_cast<int>(params.safety.steer_timeout_s * 200) - 2;
  run_ticks(hold, /*navigation=*/false);
  EXPECT_FLOAT_EQ(fw.balance().steering_mm_s(), steering);
  // ... then decays with steer_decay_tau_s toward zero.
  run_ticks(200, /*navigation=*/false);
  EXPECT_NEAR(fw.balance().steering_mm_s(), 0.0f, 1e-3f * std::abs(steering));
}

TEST_F(FirmwareTest, LineLostBrakesToAStandstillWhileBalancing) {
  calibrate_and_arm();
  // Hall readings at the calibrated null: no strip under the array.
  for (int i = 0; i < 5; ++i) hal.adc[i] = static_cast<uint16_t>(1.65 / 3.3 * 4095);
  run_ticks(200);
  ASSERT_FALSE(hal.records.empty());
  EXPECT_EQ(hal.records.back().line_lost, 1);
  EXPECT_EQ(hal.records.back().armed, 1);
  EXPECT_FLOAT_EQ(fw.balance().speed_command_mm_s(), 0.0f);
  EXPECT_TRUE(hal.drivers);
}

TEST_F(FirmwareTest, WithTheLineSeenTheCommandedSpeedRampsToCruise) {
  calibrate_and_arm();
  // A strong reading on the centre channel: line present, centred.
  for (int i = 0; i < 5; ++i) hal.adc[i] = static_cast<uint16_t>(1.65 / 3.3 * 4095);
  hal.adc[2] = static_cast<uint16_t>(1.95 / 3.3 * 4095);
  run_ticks(400);
  EXPECT_EQ(hal.records.back().line_lost, 0);
  EXPECT_NEAR(fw.balance().speed_command_mm_s(), params.balance.cruise_speed_mm_s, 1e-3);
}

TEST(FirmwareParams, DefaultsValidateAndBadValuesAreNamed) {
  FirmwareParams p;
  char why[160];
  EXPECT_TRUE(validate_params(p, why, sizeof why)) << why;
  p.balance.rate_hz = 1.0f;
  EXPECT_FALSE(validate_params(p, why, sizeof why));
  EXPECT_NE(std::string(why).find("balance.rate_hz: 1 outside ["), std::string::npos) << why;
  p = {};
  p.hall.positions_mm[4] = NAN;
  EXPECT_FALSE(validate_params(p, why, sizeof why));
  EXPECT_NE(std::string(why).find("hall.positions_mm"), std::string::npos);
  RobotFirmware fw;
  test::FakeHal hal;
  EXPECT_FALSE(fw.init(p, hal, why, sizeof why));
}

// The firmware's messages are written without printf (which needs a heap on newlib), %g-like.
TEST(FirmwareText, NumbersAsPrintfGWritesThemAndTruncation) {
  const auto g = [](float v) {
    char buf[32];
    TextBuffer(buf, sizeof buf).real(v);
    char want[32];
    std::snprintf(want, sizeof want, "%g", static_cast<double>(v));
    return std::pair<std::string, std::string>(buf, want);
  };
  for (float v : {0.0f, 1.0f, -1.0f, 12.5f, 0.002f, 1e6f, 999999.0f, -3.5e-5f, 123456.7f, 0.1f, 200.0f, 1e-4f, 5e-5f,
                  3.14159265f, 1e30f, -7.25e-12f, NAN, INFINITY, -INFINITY}) {
    const auto [got, want] = g(v);
    EXPECT_EQ(got, want) << v;
  }
  char small[8];
  TextBuffer(small, sizeof small).text("kp: ").integer(-123456).text("!");
  EXPECT_STREQ(small, "kp: -12") << "truncated, always terminated";
}

TEST(FirmwareParams, JsonLoadsThroughTheTable) {
  auto j = nlohmann::json::parse(R"({"modality": "ir", "balance": {"kp_mm_s2_per_deg": 300},
                                      "hall": {"channels": 3, "positions_mm": [10, 0, -10]}, "_note": "x"})");
  FirmwareParams p = firmware_params_from_json(j, "robot.json", "/firmware");
  EXPECT_EQ(p.modality, static_cast<int32_t>(Modality::ir));
  EXPECT_FLOAT_EQ(p.balance.kp_mm_s2_per_deg, 300.0f);
  EXPECT_EQ(p.hall.channels, 3);
  EXPECT_FLOAT_EQ(p.hall.positions_mm[2], -10.0f);
  EXPECT_FLOAT_EQ(p.balance.kd_mm_s2_per_dps, FirmwareParams{}.balance.kd_mm_s2_per_dps);  // default kept
  auto err = [](const char* text) {
    try {
      firmware_params_from_json(nlohmann::json::parse(text), "robot.json", "/firmware");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(err(R"({"balance": {"kp": 3}})"), "robot.json: /firmware/balance/kp: unknown key");
  EXPECT_NE(err(R"({"balance": {"rate_hz": 5}})").find("/firmware/balance/rate_hz: must be >= 50"), std::string::npos);
  EXPECT_NE(err(R"({"hall": {"positions_mm": [1, 2]}})").find("/firmware/hall/positions_mm: expected an array of 5"),
            std::string::npos);
  EXPECT_NE(err(R"({"modality": "sonar"})").find("/firmware/modality: must be one of hall|ir"), std::string::npos);
  EXPECT_NE(err(R"({"motor": {"microsteps": 2.5}})").find("expected an integer"), std::string::npos);
  nlohmann::json dump = firmware_params_to_json(p);
  EXPECT_EQ(dump["balance.kp_mm_s2_per_deg"]["unit"], "mm/s^2/deg");
  EXPECT_EQ(dump["modality"]["value"], "ir");
}

}  // namespace
}  // namespace magnav::fw
