#include <cmath>

#include <gtest/gtest.h>

#include "core/nelder_mead.hpp"

namespace magnav {
namespace {

double rosenbrock(const std::vector<double>& x) {
  return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
}

TEST(NelderMead, FindsTheRosenbrockValley) {
  NelderMeadOptions o;
  o.max_evaluations = 400;
  o.f_tolerance = 1e-12;
  o.x_tolerance = 1e-7;
  const auto r = minimize_nelder_mead(rosenbrock, {-1.2, 1.0}, {-2, -2}, {2, 2}, o);
  EXPECT_NEAR(r.x[0], 1.0, 1e-2);
  EXPECT_NEAR(r.x[1], 1.0, 2e-2);
  EXPECT_LT(r.f, 1e-4);
  EXPECT_LE(r.evaluations, 400);
  EXPECT_EQ(r.history.size(), static_cast<std::size_t>(r.evaluations));
}

// The unconstrained minimum (3, -5) lies outside the box: the answer is the nearest corner,
// and no evaluation ever leaves the box.
TEST(NelderMead, RespectsBoundsAndEndsOnTheActiveOnes) {
  const auto f = [](const std::vector<double>& x) {
    return std::pow(x[0] - 3, 2) + std::pow(x[1] + 5, 2) + x[2] * x[2];
  };
  const std::vector<double> lo = {0, -1, -1}, hi = {1, 1, 1};
  NelderMeadOptions o;
  o.max_evaluations = 300;
  o.f_tolerance = 1e-10;
  const auto r = minimize_nelder_mead(f, {0.5, 0.5, 0.5}, lo, hi, o);
  for (const auto& e : r.history) {
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_GE(e.x[i], lo[i]);
      EXPECT_LE(e.x[i], hi[i]);
    }
  }
  EXPECT_NEAR(r.x[0], 1.0, 1e-3);
  EXPECT_NEAR(r.x[1], -1.0, 1e-3);
  EXPECT_NEAR(r.x[2], 0.0, 1e-2);
}

TEST(NelderMead, StopsAtTheBudgetAndIsDeterministic) {
  NelderMeadOptions o;
  o.max_evaluations = 17;
  o.f_tolerance = 0;
  const auto a = minimize_nelder_mead(rosenbrock, {-1.2, 1.0}, {-2, -2}, {2, 2}, o);
  const auto b = minimize_nelder_mead(rosenbrock, {-1.2, 1.0}, {-2, -2}, {2, 2}, o);
  EXPECT_EQ(a.evaluations, 17);
  EXPECT_EQ(a.stop_reason, "max_evaluations");
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    EXPECT_EQ(a.history[k].x, b.history[k].x);
    EXPECT_EQ(a.history[k].f, b.history[k].f);
  }
  // The best is the least of what was evaluated, and it improved on the start.
  double least = a.history.front().f;
  for (const auto& e : a.history) least = std::min(least, e.f);
  EXPECT_EQ(a.f, least);
  EXPECT_LT(a.f, rosenbrock({-1.2, 1.0}));
}

TEST(NelderMead, NonFiniteValuesAreTreatedAsWorst) {
  // NaN left of x = 0.2: the search must still walk to the minimum at 0.7.
  const auto f = [](const std::vector<double>& x) { return x[0] < 0.2 ? NAN : std::pow(x[0] - 0.7, 2); };
  NelderMeadOptions o;
  o.max_evaluations = 100;
  o.f_tolerance = 1e-12;
  const auto r = minimize_nelder_mead(f, {0.1}, {0}, {1}, o);
  EXPECT_NEAR(r.x[0], 0.7, 1e-3);
}

}  // namespace
}  // namespace magnav
