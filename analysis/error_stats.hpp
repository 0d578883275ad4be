// The figures of the error over one set of samples (a region, a lap, a kind, the run):
// what the metrics report for each, worked out by analysis/metric_sets.hpp.
#pragma once

#include <cstddef>
#include <optional>

namespace magnav {

// Statistics of the error over a set of samples, weighted along the run's weighting axis
// (AlignedRun::weight_axis: time in s, or distance travelled in mm without a clock).
struct ErrorStats {
  std::size_t samples = 0;
  double span = 0.0;  // what the set's intervals cover: s, or mm travelled
  std::optional<double> max_abs_mm, rmse_mm, mean_abs_mm, mean_signed_mm;  // weighted
  std::optional<double> median_abs_mm, std_mm, sample_mean_abs_mm;         // per sample
  double abs_integral = 0.0;  // ∫|e| over the span: the IAE in mm·s, or mm² (the area between path and line)
  // The shape of the set's largest excursion, in sample order along the line (s within the
  // lap): where |e| peaked, the largest swing to the other side after it (the overshoot
  // back), and the distance along the line from the peak to the last sample above a quarter
  // of it (how far the excursion took to die away). Both null when the set ends before the
  // excursion died away: they lie past it.
  std::optional<double> peak_at_mm, rebound_mm, settle_mm;
};

}  // namespace magnav
