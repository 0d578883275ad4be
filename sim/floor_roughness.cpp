#include "sim/floor_roughness.hpp"

#include <cmath>

namespace magnav::sim {

FloorRoughness::FloorRoughness(const FloorParams& p, Rng rng) : p_(p), rng_(rng) {
  if (p_.roughness_slip_rms <= 0.0) return;
  // Start from the stationary distribution, not from a flat floor.
  for (double& s : slip_) s = rng_.normal(0.0, p_.roughness_slip_rms);
}

void FloorRoughness::roll(double left_mm, double right_mm) {
  if (p_.roughness_slip_rms <= 0.0) return;
  const double rolled[2] = {std::fabs(left_mm), std::fabs(right_mm)};
  for (int w = 0; w < 2; ++w) {
    // The exact discretisation of an Ornstein-Uhlenbeck process over distance: the result
    // does not depend on how finely the distance is cut.
    const double keep = std::exp(-rolled[w] / p_.roughness_length_mm);
    slip_[w] = keep * slip_[w] + p_.roughness_slip_rms * std::sqrt(1.0 - keep * keep) * rng_.normal(0.0, 1.0);
  }
}

}  // namespace magnav::sim
