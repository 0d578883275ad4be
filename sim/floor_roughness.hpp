// An uneven floor: a wheel rolling over small bumps and dips (tile edges, grout, the
// vinyl tape itself) covers slightly less floor per turn than its radius says, by a
// fraction that changes over centimetres. Each wheel gets its own such fraction, a
// Gauss-Markov process in the distance it rolls (standard deviation sigma, correlation
// length L); their difference steers the robot like a radius mismatch that wanders,
// the straight line's physical lateral disturbance. sigma 0 turns it off (no draws).
#pragma once

#include "sim/rng.hpp"

namespace magnav::sim {

struct FloorParams {
  double roughness_slip_rms = 0.0;    // fraction of the rolled distance lost, rms
  double roughness_length_mm = 20.0;  // over which a wheel's fraction stays alike
};

class FloorRoughness {
 public:
  FloorRoughness(const FloorParams& p, Rng rng);
  // Each wheel has rolled this far (mm, either sign) since the last call.
  void roll(double left_mm, double right_mm);
  // (slip_left - slip_right): the extra (r_right - r_left) / r the floor acts as now.
  double radius_mismatch() const { return slip_[0] - slip_[1]; }

 private:
  FloorParams p_;
  Rng rng_;
  double slip_[2] = {0.0, 0.0};
};

}  // namespace magnav::sim
