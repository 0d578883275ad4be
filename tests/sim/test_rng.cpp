// The random source's normals are normal: moments, the CDF at points across the body and
// the tails (where the ziggurat's wedges and its tail sampler take over), and streams that
// repeat by seed and differ by fork.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sim/rng.hpp"

namespace magnav::sim {
namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(Rng, NormalsHaveTheNormalsMomentsAndDistribution) {
  Rng rng(2026);
  const int n = 2'000'000;
  const std::vector<double> edges = {-4.0, -3.5, -3.0, -2.0, -1.0, -0.3, 0.0, 0.3, 1.0, 2.0, 3.0, 3.5, 4.0};
  std::vector<int> below(edges.size(), 0);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  for (int k = 0; k < n; ++k) {
    const double x = rng.normal();
    m1 += x, m2 += x * x, m3 += x * x * x, m4 += x * x * x * x;
    for (std::size_t e = 0; e < edges.size(); ++e) below[e] += x < edges[e];
  }
  m1 /= n, m2 /= n, m3 /= n, m4 /= n;
  // Standard errors at n = 2e6: mean 7e-4, variance 1e-3, skew 1.7e-3, 4th moment 7e-3.
  EXPECT_NEAR(m1, 0.0, 4e-3);
  EXPECT_NEAR(m2, 1.0, 5e-3);
  EXPECT_NEAR(m3, 0.0, 1e-2);
  EXPECT_NEAR(m4, 3.0, 4e-2);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const double p = normal_cdf(edges[e]), got = static_cast<double>(below[e]) / n;
    const double se = std::sqrt(p * (1 - p) / n);
    EXPECT_NEAR(got, p, 5 * se + 1e-7) << "P(X < " << edges[e] << ")";
  }
}

TEST(Rng, ScaledNormalsAndStreams) {
  Rng a(7), b(7);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(a.normal(3.0, 2.0), b.normal(3.0, 2.0)) << "same seed, same sequence";
  Rng c(7);
  Rng f1 = c.fork(1), f2 = c.fork(2);
  int same = 0;
  for (int k = 0; k < 100; ++k) same += f1.normal() == f2.normal();
  EXPECT_EQ(same, 0) << "forked streams are different";
  Rng s(9);
  double sum = 0, sq = 0;
  for (int k = 0; k < 200000; ++k) {
    const double x = s.normal(3.0, 2.0);
    sum += x, sq += x * x;
  }
  const double mean = sum / 200000, var = sq / 200000 - mean * mean;
  EXPECT_NEAR(mean, 3.0, 0.02);
  EXPECT_NEAR(var, 4.0, 0.06);
}

}  // namespace
}  // namespace magnav::sim
