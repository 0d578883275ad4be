// The arctangent of y/x in float arithmetic alone, no libm call: the robot and any host
// that rounds float operations the same way (the fused Cortex-M4F target and the fused
// host build, scripts/target-check.sh) get the same bits, where libm's atan2f differs by
// an ulp between newlib and glibc on some inputs.
//
// The smaller of |x|, |y| over the larger gives t in [0, 1]; above tan(pi/8) it is reduced
// by atan(t) = pi/4 + atan((t - 1)/(t + 1)) to |u| <= tan(pi/8), where an odd polynomial
// of degree 9 (the coefficients of Cephes' atanf) keeps it within 3 ulps (tests/firmware: under 4).
#pragma once

namespace magnav::fw {

// Degrees per radian and back, in float.
inline constexpr float kRadToDegF = 57.29577951308232f;
inline constexpr float kDegToRadF = 1.0f / kRadToDegF;

// atan(t) for t in [0, 1].
inline float atan_unit_rad(float t) {
  constexpr float kTanPiOver8 = 0.4142135623730950f, kQuarterPi = 0.7853981633974483f;
  float base = 0.0f, u = t;
  if (t > kTanPiOver8) {
    base = kQuarterPi;
    u = (t - 1.0f) / (t + 1.0f);
  }
  const float z = u * u;
  return base +
         ((((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z * u + u);
}

// In [-pi, pi], each quadrant as atan2 gives it; 0 for (0, 0).
inline float atan2_rad(float y, float x) {
  constexpr float kPi = 3.14159265358979f, kHalfPi = 1.5707963267948966f;
  const float ay = y < 0.0f ? -y : y, ax = x < 0.0f ? -x : x;
  if (ax == 0.0f && ay == 0.0f) return 0.0f;
  const float a = ay <= ax ? atan_unit_rad(ay / ax) : kHalfPi - atan_unit_rad(ax / ay);  // atan(|y| / |x|)
  const float q = x < 0.0f ? kPi - a : a;
  return y < 0.0f ? -q : q;
}

}  // namespace magnav::fw
