// The firmware run on a fixed sensor stream, the same on the host and on the target: a
// Hal whose inputs are a function of time in integer arithmetic only (so both sides read
// bit-identical IMU registers and ADC counts), and a record of every command the firmware
// gives, one text line per balance tick. Comparing the two logs shows what the target's
// compiler and libm change in the firmware's float arithmetic.
//
// The stream: the robot is held upright for 1 s (the firmware calibrates its gyro and
// arms), then pitches in a triangle wave of +-1.5 degrees at 0.5 Hz while the line drifts
// under the Hall array in a triangle wave of +-12 mm at 0.2 Hz.
#pragma once

#include <cstdint>

#include "firmware/hal.hpp"
#include "firmware/params.hpp"
#include "firmware/tasks.hpp"

namespace magnav::fw::target {

// Where the log goes: semihosting on the target, stdout on the host.
using WriteText = void (*)(const char* text);

// A Hal whose outputs are kept for the log: the commands a replay compares. The inputs
// (read_imu, read_adc, read_digital) are the replay's own.
class CommandKeepingHal : public Hal {
 public:
  void set_time_us(uint64_t t) { now_ = t; }
  void set_step_rate(Wheel w, float sps) override { rate_[w] = sps; }
  void enable_drivers(bool on) override { enabled_ = on; }
  uint64_t now_us() override { return now_; }
  void emit_telemetry(const TelemetryRecord& r) override { last_ = r; }

  float rate(Wheel w) const { return rate_[w]; }
  bool enabled() const { return enabled_; }
  const TelemetryRecord& last_record() const { return last_; }

 protected:
  uint64_t now_ = 0;

 private:
  float rate_[2] = {0.0f, 0.0f};
  bool enabled_ = false;
  TelemetryRecord last_;
};

// The synthetic stream's inputs.
class ReplayHal : public CommandKeepingHal {
 public:
  explicit ReplayHal(const FirmwareParams& p) : p_(p) {}
  HalStatus read_imu(ImuRaw& out) override;
  HalStatus read_adc(uint16_t* counts, int count) override;
  uint32_t read_digital() override { return 0; }

 private:
  const FirmwareParams& p_;
};

// Runs `seconds` of the stream through the firmware's two tasks at their periods (balance
// 200 Hz, navigation 50 Hz, as on the two cores) and writes one line per balance tick:
//   t_us rate_left rate_right steer_mm_s pitch_deg e_est_mm armed  (floats as IEEE-754 hex)
// Returns the number of balance ticks, or -1 when the firmware rejects its parameters.
// `tick_cost` (may be null) is called around each task's tick with 0 (balance) or 1
// (navigation) and true at the start, false at the end, for a cycle counter.
int run_replay(double seconds, WriteText write, void (*tick_cost)(int task, bool start));

// Initialises the firmware with `params`; when it refuses them, writes
// "<what>: <its reason>" and returns false.
bool init_or_report(RobotFirmware& firmware, const FirmwareParams& params, Hal& hal, const char* what, WriteText write);

// One task tick between the two calls of `cost` (may be null): start, then end.
template <class Tick>
void timed_tick(void (*cost)(int task, bool start), int task, Tick tick) {
  if (cost) cost(task, true);
  tick();
  if (cost) cost(task, false);
}

// One log line: t_us, the two step rates, the record's steering, pitch and line estimate
// (IEEE-754 hex), drivers on (0/1).
void write_log_line(uint64_t t_us, float rate_left, float rate_right, const TelemetryRecord& r, bool enabled,
                    WriteText write);

}  // namespace magnav::fw::target
