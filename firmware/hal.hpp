// The firmware's only view of the hardware. The simulator implements it; an ESP32 port
// implements it over ESP-IDF drivers (see firmware/README.md for the one-to-one map).
// Every call is non-blocking and allocation-free.
#pragma once

#include <cstdint>

namespace magnav::fw {

// Raw MPU6050 registers (ACCEL_XOUT_H .. GYRO_ZOUT_L), two's complement counts.
// Robot frame: x toward the active sensor (forward), y left, z up.
struct ImuRaw {
  int16_t ax = 0, ay = 0, az = 0;
  int16_t gx = 0, gy = 0, gz = 0;
};

enum class HalStatus : uint8_t { ok, error };

enum Wheel : uint8_t { kLeft = 0, kRight = 1 };

// One balance-tick record. The host side adds ground truth and writes telemetry.csv.
struct TelemetryRecord {
  uint64_t t_us = 0;
  float s_odom_mm = 0.0f;
  float pitch_deg = 0.0f;
  float pitch_rate_dps = 0.0f;
  float e_est_mm = 0.0f;
  int8_t line_state = 0;  // IR: -1 / 0 / +1; Hall: 1 line seen, 0 not
  uint8_t line_lost = 0;
  uint8_t armed = 0;
  float step_rate_sps[2] = {0.0f, 0.0f};
  float steer_mm_s = 0.0f;
};

class Hal {
 public:
  virtual ~Hal() = default;
  // One burst read of the IMU; error when the I2C transaction fails.
  virtual HalStatus read_imu(ImuRaw& out) = 0;
  // One conversion of each of `count` ADC channels, raw counts (12-bit on the ESP32).
  virtual HalStatus read_adc(uint16_t* counts, int count) = 0;
  // Levels of the digital inputs, bit i = input i.
  virtual uint32_t read_digital() = 0;
  // Signed step frequency of one wheel's driver (sign = DIR pin); 0 stops it.
  virtual void set_step_rate(Wheel wheel, float steps_per_s) = 0;
  // A4988 ENABLE: false lets the wheels spin free and the motors cool.
  virtual void enable_drivers(bool enabled) = 0;
  // Monotonic microseconds since boot.
  virtual uint64_t now_us() = 0;
  // The RFID reader (firmware/route.hpp): the id of a tag read since the last call, 0 for
  // none. A robot without a reader keeps this default.
  virtual uint32_t read_tag() { return 0; }
  // Non-blocking: a port drops the record when its buffer is full.
  virtual void emit_telemetry(const TelemetryRecord& record) = 0;
};

}  // namespace magnav::fw
