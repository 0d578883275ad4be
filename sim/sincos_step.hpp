// sin and cos of an angle that moves little within a physics step. The Runge-Kutta stages
// of one step evaluate the same angles (pitch, heading, each stepper's electrical lag) at
// points a fraction of a step apart; rotating the step's start values by the small
// increment costs a few multiplications instead of a libm call per stage, and is exact to
// rounding (|d| <= 0.25 rad: the series' first omitted terms are below 1e-14).
#pragma once

#include <cmath>

namespace magnav::sim {

struct SinCos {
  double s = 0.0, c = 1.0;
};

inline SinCos sincos_of(double a) { return {std::sin(a), std::cos(a)}; }

// sin and cos of (the angle of b) + d.
inline SinCos sincos_rotated(const SinCos& b, double d) {
  double sd, cd;
  if (std::abs(d) <= 0.25) {
    const double d2 = d * d;
    sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0 * (1.0 - d2 / 110.0)))));
    cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0 * (1.0 - d2 / 90.0 * (1.0 - d2 / 132.0)))));
  } else {
    sd = std::sin(d);
    cd = std::cos(d);
  }
  return {b.s * cd + b.c * sd, b.c * cd - b.s * sd};
}

}  // namespace magnav::sim
