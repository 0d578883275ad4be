// sin and cos of an angle that moves little within a physics step. The Runge-Kutta stages
// of one step evaluate the same angles (pitch, heading, each stepper's electrical lag) at
// points a fraction of a step apart; rotating the step's start values by the small
// increment costs a few multiplications instead of a libm call per stage, and is exact to
// rounding (|d| <= 0.25 rad: the series' first omitted terms are below 1e-14; fewer terms for
// the tiny increments of pitch and heading).
#pragma once

#include <cmath>

namespace magnav::sim {

struct SinCos {
  double s = 0.0, c = 1.0;
};

inline SinCos sincos_of(double a) { return {std::sin(a), std::cos(a)}; }

// sin and cos of d for the larger increments (a motor's electrical angle over a step at
// speed), out of line: the common small cases below stay small where they are inlined.
[[gnu::noinline]] inline SinCos sincos_of_large_increment(double d) {
  const double d2 = d * d;
  if (std::abs(d) <= 1.0) {
    // The series to d^19 (omitted < 1e-17).
    constexpr double s3 = -1.0 / 6, s5 = 1.0 / 120, s7 = -1.0 / 5040, s9 = 1.0 / 362880, s11 = -1.0 / 39916800,
                     s13 = 1.0 / 6227020800.0, s15 = -1.0 / 1307674368000.0, s17 = 1.0 / 355687428096000.0,
                     s19 = -1.0 / 121645100408832000.0;
    constexpr double c2 = -1.0 / 2, c4 = 1.0 / 24, c6 = -1.0 / 720, c8 = 1.0 / 40320, c10 = -1.0 / 3628800,
                     c12 = 1.0 / 479001600, c14 = -1.0 / 87178291200.0, c16 = 1.0 / 20922789888000.0,
                     c18 = -1.0 / 6402373705728000.0, c20 = 1.0 / 2432902008176640000.0;
    return {
        d * (1.0 +
             d2 * (s3 +
                   d2 * (s5 + d2 * (s7 + d2 * (s9 + d2 * (s11 + d2 * (s13 + d2 * (s15 + d2 * (s17 + d2 * s19))))))))),
        1.0 +
            d2 * (c2 +
                  d2 * (c4 +
                        d2 * (c6 +
                              d2 * (c8 + d2 * (c10 + d2 * (c12 + d2 * (c14 + d2 * (c16 + d2 * (c18 + d2 * c20)))))))))};
  }
  return {std::sin(d), std::cos(d)};
}

// sin and cos of (the angle of b) + d.
inline SinCos sincos_rotated(const SinCos& b, double d) {
  double sd, cd;
  const double ad = std::abs(d);
  if (ad == 0.0) return b;  // an RK stage at the step's start
  const double d2 = d * d;
  if (ad <= 0x1p-7) {
    // A pitch or heading change within a step: three terms each (first omitted < 1e-18).
    constexpr double s3 = -1.0 / 6, s5 = 1.0 / 120, c2 = -1.0 / 2, c4 = 1.0 / 24, c6 = -1.0 / 720;
    sd = d * (1.0 + d2 * (s3 + d2 * s5));
    cd = 1.0 + d2 * (c2 + d2 * (c4 + d2 * c6));
  } else if (ad <= 0.25) {
    // Taylor series in Horner form, coefficients 1/n! (multiplications only).
    constexpr double s3 = -1.0 / 6, s5 = 1.0 / 120, s7 = -1.0 / 5040, s9 = 1.0 / 362880, s11 = -1.0 / 39916800;
    constexpr double c2 = -1.0 / 2, c4 = 1.0 / 24, c6 = -1.0 / 720, c8 = 1.0 / 40320, c10 = -1.0 / 3628800,
                     c12 = 1.0 / 479001600;
    sd = d * (1.0 + d2 * (s3 + d2 * (s5 + d2 * (s7 + d2 * (s9 + d2 * s11)))));
    cd = 1.0 + d2 * (c2 + d2 * (c4 + d2 * (c6 + d2 * (c8 + d2 * (c10 + d2 * c12)))));
  } else {
    const SinCos r = sincos_of_large_increment(d);
    sd = r.s, cd = r.c;
  }
  return {b.s * cd + b.c * sd, b.c * cd - b.s * sd};
}

}  // namespace magnav::sim
