// A PID for embedded loops: derivative on the measurement (no kick on setpoint steps)
// through a first-order filter, an integral that never holds more than the output can
// use (anti-windup by conditional integration and clamping), and an output clamp.
#pragma once

namespace magnav::fw {

struct PidGains {
  float kp = 0.0f;
  float ki = 0.0f;              // per second
  float kd = 0.0f;              // seconds
  float d_filter_tau_s = 0.0f;  // 0: unfiltered derivative
  float out_min = -1e9f;
  float out_max = 1e9f;
};

class Pid {
 public:
  explicit Pid(const PidGains& gains = {}) : g_(gains) {}
  void set_gains(const PidGains& gains) { g_ = gains; }
  const PidGains& gains() const { return g_; }

  // One step of dt_s seconds; returns the clamped output.
  float update(float setpoint, float measurement, float dt_s);
  // Forgets the integral and the derivative history (drivers disabled, robot fell).
  void reset();

  float integral() const { return integral_; }
  float last_output() const { return output_; }

 private:
  PidGains g_;
  float integral_ = 0.0f;
  float d_filtered_ = 0.0f;
  float prev_measurement_ = 0.0f;
  float output_ = 0.0f;
  bool primed_ = false;
};

}  // namespace magnav::fw
