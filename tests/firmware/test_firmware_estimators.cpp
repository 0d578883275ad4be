#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "firmware/atan2.hpp"
#include "firmware/hall_estimator.hpp"
#include "firmware/ir_estimator.hpp"

namespace magnav::fw {
namespace {

// Bz of a 15 mm strip, 2 mm thick, magnetised through its thickness, 5 mm below the
// sensors (the paper's mounting), in gauss for Br = 0.22 T; u = lateral distance.
double strip_gauss(double u) {
  auto F = [](double x, double z) { return std::atan((x + 7.5) / z) - std::atan((x - 7.5) / z); };
  return 2200.0 / 3.14159265358979 * (F(u, 5.0) - F(u, 7.0));
}

// Five SS49E at 3.3 V with unit-to-unit spread in null and sensitivity.
struct Array {
  float positions[5] = {18, 9, 0, -9, -18};
  float null_v[5] = {1.60f, 1.66f, 1.70f, 1.63f, 1.68f};
  float mv_per_gauss[5] = {0.80f, 1.02f, 0.93f, 0.88f, 1.05f};
  void volts(double line_mm, float* out, bool field = true) const {
    for (int i = 0; i < 5; ++i) {
      out[i] = null_v[i] +
               (field ? static_cast<float>(strip_gauss(positions[i] - line_mm)) * mv_per_gauss[i] * 1e-3f : 0.0f);
    }
  }
};

HallParams calibrated(const Array& a) {
  HallParams p;
  HallCalibrator cal;
  cal.start(5);
  float v[5];
  for (int k = 0; k < 20; ++k) {
    a.volts(0, v, false);
    cal.add_null_sample(v);
  }
  for (double u = -40; u <= 40; u += 0.5) {
    a.volts(u, v);
    cal.add_sweep_sample(v);
  }
  EXPECT_TRUE(cal.finish(p));
  return p;
}

// The firmware's own arctangent: within four float ulps of the true angle (double atan2)
// everywhere round the circle, both reductions and all four quadrants, and atan2's axes.
TEST(Atan2, WithinFourUlpsOfTheTrueAngleInEveryQuadrant) {
  double worst_ulps = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double angle = -3.14159 + 6.28318 * (i + 0.5) / 20000.0;
    for (const double r : {1e-3, 0.7, 1.0, 2048.0}) {
      const float y = static_cast<float>(r * std::sin(angle)), x = static_cast<float>(r * std::cos(angle));
      const double truth = std::atan2(static_cast<double>(y), static_cast<double>(x));
      const double ulp =
          std::nextafter(static_cast<float>(std::abs(truth)), 4.0f) - static_cast<float>(std::abs(truth));
      worst_ulps = std::max(worst_ulps, std::abs(atan2_rad(y, x) - truth) / ulp);
    }
  }
  EXPECT_LT(worst_ulps, 4.0);
  EXPECT_EQ(atan2_rad(0.0f, 1.0f), 0.0f);
  EXPECT_FLOAT_EQ(atan2_rad(1.0f, 0.0f), 1.5707963f);
  EXPECT_FLOAT_EQ(atan2_rad(0.0f, -1.0f), 3.1415927f);
  EXPECT_FLOAT_EQ(atan2_rad(-1.0f, -1.0f), -2.3561945f);
  EXPECT_EQ(atan2_rad(0.0f, 0.0f), 0.0f);
}

TEST(HallEstimator, CalibratedIsMonotonicAndWithin1mmOverTheCentralSpan) {
  Array a;
  HallEstimator est;
  est.configure(calibrated(a));
  float v[5];
  double prev = -1e9, worst = 0;
  for (double u = -15; u <= 15; u += 0.25) {
    a.volts(u, v);
    LineEstimate e = est.update(v);
    ASSERT_TRUE(e.present) << u;
    EXPECT_GT(e.line_mm, prev) << "not monotonic at " << u;
    prev = e.line_mm;
    worst = std::max(worst, std::abs(e.line_mm - u));
  }
  EXPECT_LT(worst, 1.0);
}

// Two strips under the array (a fork or a merge): each sensor reads the sum of their fields.
void two_strip_volts(const Array& a, double left_mm, double right_mm, float* out) {
  for (int i = 0; i < 5; ++i) {
    const double gauss = strip_gauss(a.positions[i] - left_mm) + strip_gauss(a.positions[i] - right_mm);
    out[i] = a.null_v[i] + static_cast<float>(gauss) * a.mv_per_gauss[i] * 1e-3f;
  }
}

// One strip is one peak; two strips far enough apart are two, and the branch followed is
// the chosen side's strip alone, while the paper's average sits between them.
TEST(HallEstimator, AForkReadsAsTwoPeaksAndABranchFollowsOneOfThem) {
  Array a;
  HallEstimator est;
  est.configure(calibrated(a));
  float v[5];
  for (double u : {-9.0, -4.0, 0.0, 3.0, 9.0}) {
    a.volts(u, v);
    est.follow(Branch::centre);
    EXPECT_EQ(est.update(v).peaks, 1) << u;
    est.follow(Branch::left);
    const LineEstimate e = est.update(v);
    EXPECT_TRUE(e.present);
    EXPECT_NEAR(e.line_mm, u, 1.25) << "one strip, left branch, at " << u;
  }
  two_strip_volts(a, 12, -12, v);
  est.follow(Branch::centre);
  const LineEstimate both = est.update(v);
  EXPECT_EQ(both.peaks, 2);
  EXPECT_NEAR(both.line_mm, 0, 2.5);
  est.follow(Branch::left);
  EXPECT_NEAR(est.update(v).line_mm, 12, 3.0);
  est.follow(Branch::right);
  EXPECT_NEAR(est.update(v).line_mm, -12, 3.0);
}

// As a fork opens under the array, the left branch's estimate moves left with its strip
// and never to the right of the average: the robot is steered onto the branch, not across.
TEST(HallEstimator, AsAForkOpensTheBranchEstimateMovesWithItsStrip) {
  Array a;
  HallEstimator est;
  est.configure(calibrated(a));
  float v[5];
  double prev = -1e9;
  for (double d = 0; d <= 30; d += 1.0) {
    two_strip_volts(a, d / 2, -d / 2, v);
    est.follow(Branch::centre);
    const double centre = est.update(v).line_mm;
    est.follow(Branch::left);
    const double left = est.update(v).line_mm;
    EXPECT_GE(left, centre - 1e-3) << d;
    EXPECT_GE(left, prev - 0.3) << "the left estimate went back right at a separation of " << d;
    prev = left;
  }
  EXPECT_GT(prev, 10.0);
}

// The printed formula on raw voltages: every weight carries the ~1.65 V null, so the
// estimate is compressed toward zero. Measured here: about 1/30 of the true offset.
TEST(HallEstimator, RawFormulaIsCompressedByTheNull) {
  Array a;
  HallParams p = calibrated(a);
  p.mode = static_cast<int32_t>(HallMode::raw);
  HallEstimator est;
  est.configure(p);
  float v[5];
  a.volts(10, v);
  float at10 = est.update(v).line_mm;
  a.volts(0, v);
  float at0 = est.update(v).line_mm;  // not 0 either: the nulls differ sensor to sensor
  double slope = (at10 - at0) / 10.0;
  EXPECT_GT(slope, 0.01);
  EXPECT_LT(slope, 0.08);
  EXPECT_GT(std::abs(at0), 0.05) << "the spread in nulls biases the raw estimate";
}

TEST(HallEstimator, LineLossIsDetectedAndTheLastSideKept) {
  Array a;
  HallEstimator est;
  est.configure(calibrated(a));
  float v[5];
  a.volts(-18, v);
  EXPECT_TRUE(est.update(v).present);
  a.volts(-60, v);
  LineEstimate lost = est.update(v);
  EXPECT_FALSE(lost.present);
  EXPECT_EQ(est.last_side(), -1);
  EXPECT_FLOAT_EQ(lost.line_mm, -23.0f);
  a.volts(0, v, false);  // no strip at all
  EXPECT_FALSE(est.update(v).present);
}

TEST(HallCalibrator, ASensorThatNeverSawTheStripFails) {
  HallCalibrator cal;
  cal.start(5);
  float v[5] = {1.65f, 1.65f, 1.65f, 1.65f, 1.65f};
  cal.add_null_sample(v);
  v[0] = 1.9f;
  cal.add_sweep_sample(v);
  HallParams p;
  EXPECT_FALSE(cal.finish(p));
  EXPECT_NEAR(p.gain_per_v[0], 4.0f, 1e-3f);
  EXPECT_FLOAT_EQ(p.gain_per_v[1], 0.0f);
}

TEST(IrEstimator, DiscreteStatesAndLost) {
  IrEstimator ir;
  IrParams p;
  ir.configure(p);
  EXPECT_FLOAT_EQ(ir.update(0b11).line_mm, 0.0f);  // both on the line
  EXPECT_EQ(ir.state(), 0);
  LineEstimate left = ir.update(0b01);  // only the left module on the line
  EXPECT_EQ(ir.state(), 1);
  EXPECT_FLOAT_EQ(left.line_mm, p.error_step_mm);
  EXPECT_TRUE(left.present);
  LineEstimate lost = ir.update(0b00);
  EXPECT_FALSE(lost.present);
  EXPECT_FLOAT_EQ(lost.line_mm, p.lost_states * p.error_step_mm);  // held toward the left
  EXPECT_EQ(ir.update(0b10).line_mm, -p.error_step_mm);
  // Modules that pull low on black.
  p.line_level = 0;
  ir.configure(p);
  EXPECT_EQ(ir.update(0b00).line_mm, 0.0f);
}

}  // namespace
}  // namespace magnav::fw
