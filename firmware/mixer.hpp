// The signal mixer and step generation: left = common + steering, right = common -
// steering (mm/s of wheel rim relative to the body), each clamped to the driver's step
// rate, converted to microsteps/s. Positive steering speeds up the left wheel, which
// turns the robot clockwise seen from above (to its right).
//
// Odometry integrates the step rates actually commanded: with steppers that is the step
// count, so "distance travelled" needs no encoder (and drifts when the motor slips).
#pragma once

#include "firmware/params.hpp"

namespace magnav::fw {

struct StepRates {
  float left_sps = 0.0f;
  float right_sps = 0.0f;
};

StepRates mix_to_step_rates(float common_mm_s, float steering_mm_s, const FirmwareParams& p);

class StepOdometry {
 public:
  void configure(const FirmwareParams& p);
  void update(const StepRates& rates, float dt_s);
  void reset() { steps_left_ = steps_right_ = 0.0, offset_mm_ = 0.0f; }
  // Mean wheel travel relative to the body, mm (from where set_distance_mm last put it).
  float distance_mm() const;
  // The distance driven is now d (a known place: a route tag); travel counts on from it.
  void set_distance_mm(float d);
  // Heading change from the step difference, rad (+ counter-clockwise).
  float heading_rad() const;

 private:
  double steps_left_ = 0.0, steps_right_ = 0.0;
  float mm_per_step_ = 0.0f;
  float track_width_mm_ = 1.0f;
  float offset_mm_ = 0.0f;
};

}  // namespace magnav::fw
