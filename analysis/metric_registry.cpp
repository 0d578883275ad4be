#include "analysis/metric_registry.hpp"

#include <algorithm>

namespace magnav {

namespace {

// Plain member reads (no call into metrics.cpp: the fuzzed check links this alone).
constexpr MetricInfo kHeadline[] = {
    {"distance_mm", "distance", "mm", Better::higher,
     [](const RunMetrics& m) -> std::optional<double> { return m.distance_mm; }},
    {"overall.rmse_mm", "RMSE", "mm", Better::lower, [](const RunMetrics& m) { return m.primary.overall.rmse_mm; }},
    // The IAE is a time integral: a log without a clock has none (metrics.json: null).
    {"overall.iae_mm_s", "IAE", "mm s", Better::lower,
     [](const RunMetrics& m) -> std::optional<double> {
       if (m.primary.overall.samples == 0 || m.weighting != Weighting::time) return std::nullopt;
       return m.primary.overall.abs_integral;
     }},
    {"overall.max_abs_mm", "max |e|", "mm", Better::lower,
     [](const RunMetrics& m) { return m.primary.overall.max_abs_mm; }},
    {"by_kind.straight.max_abs_mm", "max |e|, straights", "mm", Better::lower,
     [](const RunMetrics& m) { return m.primary.kind(RegionKind::straight).stats.max_abs_mm; }},
    {"by_kind.turn90.max_abs_mm", "max |e|, 90° turns", "mm", Better::lower,
     [](const RunMetrics& m) { return m.primary.kind(RegionKind::turn90).stats.max_abs_mm; }},
    {"by_kind.light_zone.max_abs_mm", "max |e|, light zones", "mm", Better::lower,
     [](const RunMetrics& m) { return m.primary.kind(RegionKind::light_zone).stats.max_abs_mm; }},
    {"by_kind.curve.steady_state_mm", "curve steady state", "mm", Better::lower,
     [](const RunMetrics& m) { return m.primary.kind(RegionKind::curve).steady_state_mm; }},
    {"pitch.std_deg", "pitch std", "deg", Better::lower, [](const RunMetrics& m) { return m.pitch_std_deg; }},
};

}  // namespace

std::span<const MetricInfo> headline_metrics() { return kHeadline; }

const MetricInfo* find_metric(std::string_view path) {
  const auto it =
      std::find_if(std::begin(kHeadline), std::end(kHeadline), [&](const MetricInfo& m) { return m.path == path; });
  return it == std::end(kHeadline) ? nullptr : &*it;
}

}  // namespace magnav
