// Small statistics over plain samples.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace magnav {

// A double's bits as an unsigned key in the same order as the values (negatives' bits
// reversed, positives' sign set): -0 sorts just below +0, NaN is not a value here.
inline uint64_t order_key(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return (b >> 63) ? ~b : (b | (uint64_t{1} << 63));
}

// The k-th smallest of v (0-based, k < v.size()); reorders v. One pass counts the keys'
// top 14 bits (sign, exponent, 2 mantissa bits: 4 bins an octave; 64 KB of counts, from
// the heap's reused memory rather than fresh pages), a second gathers the one bin that
// holds rank k to the front, and nth_element selects within it (a bin holds one sign, so
// `<` orders it fully): for a million errors ~4x less work than nth_element over them
// all, and the same element.
inline double kth_smallest_in_place(std::span<double> v, std::size_t k) {
  constexpr std::size_t kSmall = 4096;  // below this, nth_element outright is as quick
  std::span<double> within = v;
  if (v.size() >= kSmall) {
    constexpr int kShift = 50;
    std::vector<uint32_t> bins(std::size_t{1} << (64 - kShift), 0);
    for (const double x : v) ++bins[order_key(x) >> kShift];
    std::size_t bin = 0;
    while (bins[bin] <= k) k -= bins[bin++];
    const auto end = std::partition(v.begin(), v.end(), [bin](double x) { return (order_key(x) >> kShift) == bin; });
    within = std::span<double>(v.begin(), end);
  }
  std::nth_element(within.begin(), within.begin() + static_cast<long>(k), within.end());
  return within[k];
}

// The median (the upper one for an even count), NAN for no samples; reorders `v`.
inline double median_in_place(std::span<double> v) {
  if (v.empty()) return NAN;
  return kth_smallest_in_place(v, v.size() / 2);
}
inline double median_in_place(std::vector<double>& v) { return median_in_place(std::span<double>(v)); }

// The same of a copy.
inline double median_of(std::vector<double> v) { return median_in_place(v); }

// The q-quantile (0..1) by linear interpolation between order statistics (type 7, the
// default of R and NumPy); NAN for no samples.
inline double quantile_of(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace magnav
