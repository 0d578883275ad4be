// The balance task's small signal blocks, one concern each (as PX4 keeps its filters):
// a slew-rate limiter for the speed command, a first-order low-pass for the ground speed,
// and an exponential decay for a steering command gone stale. Float arithmetic, no state
// beyond one value, no heap.
#pragma once

#include <cmath>

namespace magnav::fw {

// Moves toward a target by at most rate * dt a call.
class SlewRateLimiter {
 public:
  void reset(float value) { value_ = value; }
  float update(float target, float max_rate_per_s, float dt_s) {
    const float step = max_rate_per_s * dt_s;
    const float change = target - value_;
    value_ += change > step ? step : (change < -step ? -step : change);
    return value_;
  }
  float value() const { return value_; }

 private:
  float value_ = 0.0f;
};

// y += a (x - y), a = dt / (tau + dt): the discrete first-order low-pass whose time
// constant is tau at any loop rate; tau <= 0 passes the input through.
class LowPassFilter {
 public:
  void reset(float value) { value_ = value; }
  float update(float x, float tau_s, float dt_s) {
    const float a = tau_s > 0.0f ? dt_s / (tau_s + dt_s) : 1.0f;
    value_ += a * (x - value_);
    return value_;
  }
  float value() const { return value_; }

 private:
  float value_ = 0.0f;
};

// A value that decays toward zero with time constant tau, once nothing refreshes it.
class DecayingHold {
 public:
  void set(float value) { value_ = value; }
  float decay(float tau_s, float dt_s) {
    value_ *= std::exp(-dt_s / tau_s);
    return value_;
  }
  float value() const { return value_; }

 private:
  float value_ = 0.0f;
};

}  // namespace magnav::fw
