// Small statistics over plain samples.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

namespace magnav {

// The median (the upper one for an even count), NAN for no samples; reorders `v`.
inline double median_in_place(std::span<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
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
