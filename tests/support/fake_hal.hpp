// A scriptable HAL for firmware tests: time advances only when the test says so, the
// IMU and ADC return what the test sets, and every output is recorded.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "firmware/hal.hpp"

namespace magnav::test {

class FakeHal : public fw::Hal {
 public:
  uint64_t t_us = 0;
  fw::ImuRaw imu;
  bool imu_fails = false;
  uint16_t adc[8] = {2048, 2048, 2048, 2048, 2048, 2048, 2048, 2048};
  uint32_t digital = 0;
  float step_rate[2] = {0, 0};
  bool drivers = false;
  int enable_calls = 0;
  std::vector<fw::TelemetryRecord> records;

  fw::HalStatus read_imu(fw::ImuRaw& out) override {
    out = imu;
    return imu_fails ? fw::HalStatus::error : fw::HalStatus::ok;
  }
  fw::HalStatus read_adc(uint16_t* counts, int count) override {
    for (int i = 0; i < count; ++i) counts[i] = adc[i];
    return fw::HalStatus::ok;
  }
  uint32_t read_digital() override { return digital; }
  void set_step_rate(fw::Wheel w, float sps) override { step_rate[w] = sps; }
  void enable_drivers(bool on) override {
    drivers = on;
    ++enable_calls;
  }
  uint64_t now_us() override { return t_us; }
  void emit_telemetry(const fw::TelemetryRecord& r) override {
    if (keep_records) records.push_back(r);
  }
  bool keep_records = true;

  // Upright and still, pitch_deg forward, with a gyro bias in deg/s.
  void set_pitch(double pitch_deg, double rate_dps = 0.0, double bias_dps = 0.0) {
    const double r = pitch_deg * 3.14159265358979 / 180.0;
    imu.ax = static_cast<int16_t>(-16384.0 * std::sin(r));
    imu.az = static_cast<int16_t>(16384.0 * std::cos(r));
    imu.gy = static_cast<int16_t>(131.0 * (rate_dps + bias_dps));
  }
};

}  // namespace magnav::test
