// Small statistics over plain samples.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace magnav {

// The median (the upper one for an even count), NAN for no samples; reorders `v`.
inline double median_in_place(std::vector<double>& v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The same of a copy.
inline double median_of(std::vector<double> v) { return median_in_place(v); }

}  // namespace magnav
