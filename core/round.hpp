// Rounding to an integer without a libm call (std::lround is one: ~20 instructions a
// call, and the simulator's IMU quantises six axes 200 times a second).
#pragma once

#include <cstdint>

namespace magnav {

// The nearest integer, halfway cases away from zero: std::lround's result for |x| < 2^62.
// The truncation is exact there, and so is x minus it (the fraction), so the comparison
// with one half decides as lround does, 0.49999999999999994 included.
inline int64_t round_half_away(double x) {
  const auto t = static_cast<int64_t>(x);
  const double fraction = x - static_cast<double>(t);
  return t + (fraction >= 0.5) - (fraction <= -0.5);
}

}  // namespace magnav
