// Plane geometry on the floor, in millimetres and radians.
// World frame: x right, y up (left of a robot heading +x), angles counter-clockwise.
#pragma once

#include <cmath>
#include <numbers>

namespace magnav {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kRadToDeg = 180.0 / kPi;  // 57.29577951308232, to the last bit

constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

struct Vec2 {
  double x_mm = 0.0;
  double y_mm = 0.0;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x_mm + b.x_mm, a.y_mm + b.y_mm}; }
constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x_mm - b.x_mm, a.y_mm - b.y_mm}; }
constexpr Vec2 operator*(double k, Vec2 a) { return {k * a.x_mm, k * a.y_mm}; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x_mm * b.x_mm + a.y_mm * b.y_mm; }
// z of the 3-D cross product: > 0 when b points to the left of a.
constexpr double cross(Vec2 a, Vec2 b) { return a.x_mm * b.y_mm - a.y_mm * b.x_mm; }
// sqrt of the sum, not std::hypot: millimetre magnitudes cannot overflow, and hypot's
// care costs several times as much on the projection hot path.
inline double norm(Vec2 a) { return std::sqrt(a.x_mm * a.x_mm + a.y_mm * a.y_mm); }

inline Vec2 unit_from_heading(double heading_rad) { return {std::cos(heading_rad), std::sin(heading_rad)}; }
// Left-hand normal of a heading (the direction of positive lateral offset).
inline Vec2 left_normal(double heading_rad) { return {-std::sin(heading_rad), std::cos(heading_rad)}; }

// Wraps an angle into (-pi, pi]. Nearly every angle handed in is a difference of two
// wrapped ones, within a turn of the range: there it is one exact subtraction (a and 2 pi
// are within a factor of two, so a - 2 pi is exact, as std::remainder's result is) instead
// of a libm call; the same double as the general path, which takes the rest.
inline double wrap_angle_rad(double a) {
  if (a > -kPi && a <= kPi) return a;
  if (a > -9.0 && a < 9.0) {  // 9 < 3 pi: one turn off
    const double r = a > 0.0 ? a - 2.0 * kPi : a + 2.0 * kPi;
    return r == 0.0 ? std::copysign(0.0, a) : r;  // a zero remainder keeps a's sign
  }
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

struct Pose2 {
  Vec2 position;
  double heading_rad = 0.0;
};

}  // namespace magnav
