// A NEMA 17 hybrid stepper on an A4988 driver. The driver advances the commanded shaft
// angle one microstep per STEP pulse; the rotor is pulled toward it by a torque that is
// sinusoidal in the electrical angle, T(w) sin(N_r (theta_cmd - alpha)), whose amplitude
// (the pull-out torque) falls with speed as back-EMF eats the drive voltage. When the
// motion asks for more torque than that, the rotor falls behind; past half an electrical
// cycle it snaps to the next equilibrium and the motor has lost four full steps, which
// the robot's step-count odometry never learns about.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "core/round.hpp"

namespace magnav::sim {

struct StepperParams {
  int full_steps_per_rev = 200;
  int microsteps = 16;
  double holding_torque_nm = 0.32;   // at the A4988's current limit
  double corner_speed_rad_s = 25.0;  // T = T_hold / sqrt(1 + (w / w_c)^2): half at sqrt(3) w_c
  double damping_nm_s = 0.085;       // viscous, relative to the commanded motion
  int rotor_teeth = 50;              // 200 full steps = 50 electrical cycles
  double free_drag_nm_s = 0.002;     // drivers disabled: bearings and detent only
  // The A4988's microsteps are not equal: its current table and the motor's detent torque
  // put each microstep's equilibrium off the ideal by a pattern that repeats every full
  // step. Amplitude in full steps (0: ideal microsteps).
  double microstep_error_full_steps = 0.0;
};

// The driver's state: the STEP rate, the pulses issued, and a rate change the firmware has
// commanded for a moment inside the coming step (times are absolute, simulated seconds).
struct StepperState {
  double rate_sps = 0.0;     // commanded microsteps per second (signed)
  double phase_steps = 0.0;  // commanded position, fractional microsteps
  int64_t steps = 0;         // STEP pulses issued (signed): floor(phase)
  bool enabled = false;
  double next_rate_sps = 0.0;
  double rate_switch_s = INFINITY;  // when next_rate_sps takes over
};

// The firmware sets the STEP rate at at_s: at once if that is not after now_s, else it is
// kept for the step that contains at_s.
void stepper_command_rate(StepperState& s, double sps, double at_s, double now_s);
inline bool stepper_rate_change_pending(const StepperState& s) { return s.rate_switch_s != INFINITY; }
// The commanded phase (fractional microsteps) and rate t seconds after now_s: piecewise
// linear in time, the pending change taken at its moment.
inline double stepper_phase_after_steps(const StepperState& s, double now_s, double t) {
  const double switch_t = s.rate_switch_s - now_s;
  if (t <= switch_t) return s.phase_steps + s.rate_sps * t;
  return s.phase_steps + s.rate_sps * switch_t + s.next_rate_sps * (t - switch_t);
}
inline double stepper_rate_after_sps(const StepperState& s, double now_s, double t) {
  return t < s.rate_switch_s - now_s ? s.rate_sps : s.next_rate_sps;
}
// Emits the STEP pulses due over the dt after now_s, taking the pending rate change if it
// falls inside.
void stepper_advance(StepperState& s, double now_s, double dt);

// Full steps lost, from the electrical lag N_r (theta_cmd - alpha): how far the rotor sits
// from the commanded angle, in whole electrical cycles (4 full steps each).
inline int64_t stepper_full_steps_of_lag(double electrical_lag_rad) {
  return 4 * round_half_away(electrical_lag_rad / 6.283185307179586);
}

// Called at every Runge-Kutta stage, hence defined here, inline.

inline double stepper_rad_per_step(const StepperParams& p) {
  return 6.283185307179586 / static_cast<double>(p.full_steps_per_rev * p.microsteps);
}

// Where the rotor's equilibrium sits after `steps` microsteps: the ideal angle, off by the
// microstep error's pattern (a sine over each full step) when the driver has one.
inline double stepper_angle_of_steps_rad(const StepperParams& p, double steps) {
  const double ideal = steps * stepper_rad_per_step(p);
  if (p.microstep_error_full_steps == 0.0) return ideal;
  const double full_step_rad = 6.283185307179586 / static_cast<double>(p.full_steps_per_rev);
  return ideal + p.microstep_error_full_steps * full_step_rad * std::sin(6.283185307179586 * steps / p.microsteps);
}

// stepper_angle_of_steps_rad for whole step counts, without a sine per call: the microstep
// error repeats every full step, so its `microsteps` offsets are tabulated once. The
// simulator asks for this at every Runge-Kutta stage of both motors.
class StepperAngleTable {
 public:
  static constexpr int kMaxMicrosteps = 256;  // the scenario's declared range
  explicit StepperAngleTable(const StepperParams& p);
  double angle_rad(int64_t steps) const {
    // A4988s microstep by powers of two: a mask instead of a division, when it can.
    return static_cast<double>(steps) * rad_per_step_ + offset_rad_[static_cast<std::size_t>(residue(steps))];
  }
  // The commanded angle t seconds on at the current rate.
  double commanded_after_rad(const StepperState& s, double t_s) const {
    return angle_rad(static_cast<int64_t>(std::floor(s.phase_steps + s.rate_sps * t_s)));
  }
  double commanded_rad(const StepperState& s) const { return angle_rad(s.steps); }
  double rad_per_step() const { return rad_per_step_; }
  // The staircase angle_rad(floor(p)) averaged over p running evenly from p_a to p_b (either
  // order), in closed form: what a stretch of constant STEP rate commands on average.
  // Inline: six to eight calls a physics step.
  double mean_angle_rad(double p_a, double p_b) const {
    const double lo = p_a < p_b ? p_a : p_b, hi = p_a < p_b ? p_b : p_a;
    // Measured from the first level's step n0, so that the sums stay small and exact.
    const int64_t n0 = floor_to_int(lo);
    const double n0_d = static_cast<double>(n0), b = hi - n0_d;
    if (b < 1.0) return angle_rad(n0);  // no pulse in the stretch
    const double a = lo - n0_d;         // in [0, 1], 1 only by rounding
    // A stretch too short to weigh its two levels: either is the command somewhere in it.
    if (b - a < 1e-12) return angle_rad(floor_to_int(hi));
    const int64_t m = floor_to_int(b);  // levels passed after n0's
    const double md = static_cast<double>(m);
    // The ideal part: the integral of floor(v) from a to b (zero below 1), m b - m (m + 1) / 2.
    const double ideal = md * b - 0.5 * md * (md + 1.0);
    if (!has_offsets_) return n0_d * rad_per_step_ + rad_per_step_ * ideal / (b - a);
    // The offsets' part: the whole levels n0 .. n0 + m - 1 (a run of the repeating pattern:
    // whole cycles, then a difference of prefix sums), then the level reached at b for its
    // fraction, less the part of n0's before a.
    const int64_t r0 = residue(n0);
    const int64_t cycles = mask_ >= 0 ? m >> shift_ : m / microsteps_, rest = m - cycles * microsteps_;
    const double whole = static_cast<double>(cycles) * prefix(microsteps_) + prefix(r0 + rest) - prefix(r0);
    const double offsets = whole + (b - md) * offset(residue(n0 + m)) - a * offset(r0);
    return n0_d * rad_per_step_ + (rad_per_step_ * ideal + offsets) / (b - a);
  }
  static int64_t floor_to_int(double x) {
    const int64_t i = static_cast<int64_t>(x);
    return i - (static_cast<double>(i) > x ? 1 : 0);
  }

 private:
  int64_t residue(int64_t steps) const {
    int64_t k = mask_ >= 0 ? (steps & mask_) : steps % microsteps_;
    return k < 0 ? k + microsteps_ : k;
  }
  double offset(int64_t k) const { return offset_rad_[static_cast<std::size_t>(k)]; }
  double prefix(int64_t j) const { return offset_prefix_[static_cast<std::size_t>(j)]; }

  double rad_per_step_;
  int64_t microsteps_;
  int64_t mask_;   // microsteps - 1 for a power of two, else -1
  int shift_ = 0;  // log2(microsteps) for a power of two
  bool has_offsets_ = false;
  std::array<double, kMaxMicrosteps> offset_rad_{};
  // offset_prefix_[j]: the offsets of microsteps 0 .. j-1 summed, over two full steps, so
  // that any run of fewer than `microsteps` consecutive offsets is one difference.
  std::array<double, 2 * kMaxMicrosteps + 1> offset_prefix_{};
};

// N_r (theta_cmd - alpha): how far the rotor trails the command, in electrical radians.
inline double stepper_electrical_lag_rad(const StepperParams& p, const StepperAngleTable& angles, const StepperState& s,
                                         double alpha) {
  return p.rotor_teeth * (angles.commanded_rad(s) - alpha);
}

inline double stepper_pullout_torque_nm(const StepperParams& p, double speed_rad_s) {
  const double w = speed_rad_s / p.corner_speed_rad_s;
  return p.holding_torque_nm / std::sqrt(1.0 + w * w);
}

// stepper_torque_nm from sin of the electrical lag (see stepper_electrical_lag_rad), for
// callers that evaluate it cheaply at Runge-Kutta stages (sincos_step.hpp).
// cmd_rate_rad_s: the commanded shaft speed, STEP rate x angle per microstep.
inline double stepper_torque_from_sin_lag_nm(const StepperParams& p, bool enabled, double cmd_rate_rad_s,
                                             double sin_lag, double alpha_dot) {
  if (!enabled) return -p.free_drag_nm_s * alpha_dot;
  return stepper_pullout_torque_nm(p, alpha_dot) * sin_lag - p.damping_nm_s * (alpha_dot - cmd_rate_rad_s);
}
// Torque on the wheel (N m) for shaft angle alpha and rate alpha_dot, both relative to
// the body, with the lag's sine from libm (the simulator rotates it instead).
inline double stepper_torque_nm(const StepperParams& p, const StepperAngleTable& angles, const StepperState& s,
                                double alpha, double alpha_dot) {
  return stepper_torque_from_sin_lag_nm(p, s.enabled, s.rate_sps * angles.rad_per_step(),
                                        std::sin(stepper_electrical_lag_rad(p, angles, s, alpha)), alpha_dot);
}

}  // namespace magnav::sim
