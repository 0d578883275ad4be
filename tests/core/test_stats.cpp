#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/format.hpp"
#include "core/geometry.hpp"
#include "core/round.hpp"
#include "core/stats.hpp"

namespace magnav {
namespace {

// The k-th smallest by the bins (n >= 4096) is the sorted values' element k, whatever the
// values' spread: both signs and both zeros, one crowded bin, ties, every rank class.
TEST(Stats, TheKthSmallestByBinsIsTheSortedValuesElementK) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 3.0);
  const auto check = [](const std::vector<double>& values, const char* what) {
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k : {std::size_t{0}, values.size() / 3, values.size() / 2, values.size() - 1}) {
      std::vector<double> v = values;
      const double got = kth_smallest_in_place(v, k);
      EXPECT_EQ(got, sorted[k]) << what << ", k = " << k;
      std::vector<double> back = v;
      std::sort(back.begin(), back.end());
      EXPECT_EQ(back, sorted) << what << ": reordered, not changed";
    }
  };
  std::vector<double> spread(20001), rounded(50000), crowded(10000), zeros(8192);
  for (double& x : spread) x = normal(rng);
  for (double& x : rounded) x = std::round(std::abs(normal(rng)) * 1e4) / 1e4;  // |e| at 0.1 um: many ties
  for (double& x : crowded) x = 1.0 + 1e-9 * normal(rng);                       // all in one bin
  for (std::size_t i = 0; i < zeros.size(); ++i) zeros[i] = i % 3 == 0 ? -0.0 : i % 3 == 1 ? 0.0 : -1.0;
  check(spread, "normal values");
  check(rounded, "rounded magnitudes");
  check(crowded, "one crowded bin");
  check(zeros, "zeros of both signs and -1");
  // The median is the upper one of an even count, as before.
  std::vector<double> even(5000);
  for (std::size_t i = 0; i < even.size(); ++i) even[i] = static_cast<double>((i * 7919) % 5000);
  EXPECT_EQ(median_in_place(even), 2500.0);
}

// The selector's k-th smallest of magnitudes is the sorted values' element k for sets small
// enough to gather outright and large ones counted bin by bin: spread values, many ties, one
// crowded bin (refined to its next bits), one value repeated (every bit refined), zeros,
// subnormals, infinities and magnitudes over 600 octaves; and however the values are read
// again (here backwards).
TEST(Stats, TheMagnitudeSelectorsKthSmallestIsTheSortedValuesElementK) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 3.0);
  std::uniform_real_distribution<double> octave(-300.0, 300.0);
  MagnitudeSelector selector;  // one, reused set after set
  const auto check = [&](const std::vector<double>& values, const std::string& what) {
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t n = values.size();
    for (std::size_t k : {std::size_t{0}, n / 3, n / 2, n - 1, std::size_t(rng() % n)}) {
      selector.start(n);
      for (const double a : values) selector.count(a);
      int rereads = 0;
      const double got = selector.kth_smallest(k, [&](auto&& visit) {
        ++rereads;
        for (std::size_t i = n; i-- > 0;) visit(values[i]);
      });
      EXPECT_EQ(got, sorted[k]) << what << " (" << n << " values), k = " << k;
      EXPECT_LE(rereads, 4) << what;
    }
  };
  for (const std::size_t n :
       {std::size_t{1}, std::size_t{7}, std::size_t{8192}, std::size_t{8193}, std::size_t{120001}}) {
    std::vector<double> spread(n), rounded(n), crowded(n), repeated(n, 2.5), zeros(n), wide(n);
    for (double& x : spread) x = std::abs(normal(rng));
    for (double& x : rounded) x = std::round(std::abs(normal(rng)) * 1e3) / 1e3;  // at 1 um: many ties
    for (double& x : crowded) x = 1.0 + 1e-12 * std::abs(normal(rng));            // one bin, then the next bits
    for (std::size_t i = 0; i < n; ++i)
      zeros[i] = i % 4 == 0 ? 0.0 : i % 4 == 1 ? 5e-324 : i % 4 == 2 ? INFINITY : 1e-310;
    for (double& x : wide) x = std::pow(2.0, octave(rng));
    const std::string size = std::to_string(n);
    check(spread, "spread magnitudes");
    check(rounded, "rounded magnitudes");
    check(crowded, "one crowded bin");
    check(repeated, "one value repeated");
    check(zeros, "zeros, subnormals and infinities");
    check(wide, "magnitudes over 600 octaves");
  }
}

TEST(Stats, OrderKeysSortAsTheirValues) {
  const double ordered[] = {-INFINITY, -1e300, -2.5, -1e-300, -0.0, 0.0, 1e-300, 2.5, 1e300, INFINITY};
  for (std::size_t i = 1; i < std::size(ordered); ++i) {
    EXPECT_LT(order_key(ordered[i - 1]), order_key(ordered[i])) << ordered[i - 1] << " before " << ordered[i];
  }
}

// The inline rounding is std::lround wherever lround's result fits: halves away from zero,
// the largest double below one half, both signs, integers and large values.
TEST(Round, HalfAwayFromZeroAsLroundIs) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> wide(-70000.0, 70000.0);
  std::vector<double> xs = {0.0,
                            -0.0,
                            0.5,
                            -0.5,
                            3.5,
                            -3.5,
                            2.5,
                            -2.5,
                            0.49999999999999994,
                            -0.49999999999999994,
                            4503599627370495.5,
                            -4503599627370495.5,
                            9007199254740993.0,
                            1e18,
                            -1e18,
                            32767.5,
                            -32768.5};
  for (int i = 0; i < 100000; ++i) xs.push_back(wide(rng));
  for (int i = 0; i < 1000; ++i) xs.push_back(std::nextafter(static_cast<double>(i) + 0.5, (i % 2) ? 0.0 : 1e9));
  for (const double x : xs) EXPECT_EQ(round_half_away(x), std::lround(x)) << x;
}

// The wrap's shortcut for angles within a turn of the range gives std::remainder's double:
// at and beside the range's ends, a turn off, near the shortcut's edge (9 rad), far out.
TEST(Geometry, AWrappedAngleIsTheRemaindersDouble) {
  const auto by_remainder = [](double a) {
    a = std::remainder(a, 2.0 * kPi);
    return a <= -kPi ? a + 2.0 * kPi : a;
  };
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> near(-10.0, 10.0), far(-1e4, 1e4);
  std::vector<double> as = {0.0, -0.0, kPi, -kPi, 2 * kPi, -2 * kPi, 3 * kPi, -3 * kPi, 9.0, -9.0, 1e300, -1e300};
  for (const double a : std::vector<double>(as)) {
    as.push_back(std::nextafter(a, INFINITY));
    as.push_back(std::nextafter(a, -INFINITY));
  }
  for (int i = 0; i < 100000; ++i) as.push_back(near(rng)), as.push_back(far(rng));
  for (const double a : as) {
    const double w = wrap_angle_rad(a);
    EXPECT_EQ(std::bit_cast<uint64_t>(w), std::bit_cast<uint64_t>(by_remainder(a))) << a;
    EXPECT_TRUE(w > -kPi && w <= kPi) << a;
  }
  EXPECT_TRUE(std::isnan(wrap_angle_rad(NAN)));
}

}  // namespace
}  // namespace magnav

namespace magnav {
namespace {

// RFC 4648's own test vectors (section 10), and the escaper's five characters.
TEST(Format, Base64IsRfc4648AndMarkupEscapesItsFour) {
  const std::pair<const char*, const char*> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [in, out] : vectors) EXPECT_EQ(base64_encode(in), out) << in;
  EXPECT_EQ(base64_encode(std::string("\xff\x00\x80", 3)), "/wCA");
  EXPECT_EQ(markup_escape("a<b & \"c\">'d'"), "a&lt;b &amp; &quot;c&quot;&gt;'d'");
}

}  // namespace
}  // namespace magnav
