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

// The k-th smallest of a set of non-negative values that can be read again (a set of a
// log's samples, read where they lie rather than copied out), exactly the sorted values'
// element k. Each value is counted once by its top 16 bits as it is first read (exponent
// and 4 mantissa bits: 16 bins an octave); then the bin that holds rank k is counted again
// by its next 16 bits while it holds more than a few thousand values, and gathered and
// selected in once it does not. Memory: 256 KB of counts and one bin's values, however
// many values (a million errors' median then costs no 8 MB copy; a bin near the median
// of a spread of errors holds ~2 % of them). A small set is gathered outright.
class MagnitudeSelector {
 public:
  // A set of n values: count() each once, then kth_smallest().
  void start(std::size_t n) {
    direct_ = n <= kGatherAtMost;
    gathered_.clear();
    if (!direct_) counts_.assign(kBins, 0);
  }
  void count(double a) {
    if (direct_)
      gathered_.push_back(a);
    else
      ++counts_[key(a) >> 48];
  }
  // for_each(visit) calls visit(a) for each value of the set again (in any order); it is
  // called only for a large set, up to 4 times.
  template <class ForEach>
  double kth_smallest(std::size_t k, ForEach&& for_each) {
    if (!direct_) {
      uint64_t prefix = 0;  // the bits of rank k's value found so far, above `shift`
      for (int shift = 48;; shift -= 16) {
        std::size_t bin = 0;
        while (counts_[bin] <= k) k -= counts_[bin++];
        prefix |= static_cast<uint64_t>(bin) << shift;
        if (shift == 0) return value_of(prefix);  // every bit known: all the bin's values are it
        const uint64_t known = ~uint64_t{0} << shift;
        if (counts_[bin] <= kGatherAtMost) {
          gathered_.clear();
          for_each([&](double a) {
            if ((key(a) & known) == prefix) gathered_.push_back(a);
          });
          break;
        }
        counts_.assign(kBins, 0);
        const int next = shift - 16;
        for_each([&](double a) {
          if ((key(a) & known) == prefix) ++counts_[(key(a) >> next) & (kBins - 1)];
        });
      }
    }
    std::nth_element(gathered_.begin(), gathered_.begin() + static_cast<long>(k), gathered_.end());
    return gathered_[k];
  }

 private:
  static constexpr std::size_t kBins = std::size_t{1} << 16, kGatherAtMost = 8192;
  // A non-negative double's bits order it (-0 taken as +0).
  static uint64_t key(double a) {
    uint64_t b;
    std::memcpy(&b, &a, sizeof b);
    return b & ~(uint64_t{1} << 63);
  }
  static double value_of(uint64_t bits) {
    double a;
    std::memcpy(&a, &bits, sizeof a);
    return a;
  }
  bool direct_ = true;
  std::vector<uint32_t> counts_;
  std::vector<double> gathered_;
};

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
