// The run-wide figures a user gates CI on, sweeps and tunes: one table of each figure's
// path in metrics.json, its unit, which way is better, and how it is read from RunMetrics
// (its primary channel). `magnav check` compares a baseline over these, a sweep's default
// columns are these, and the tuner's objectives are read through them; a test holds every
// entry's reading equal to what metrics.json writes at its path.
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "analysis/metrics.hpp"

namespace magnav {

enum class Better { lower, higher };

struct MetricInfo {
  std::string_view path;   // in metrics.json (dots between keys)
  std::string_view label;  // as a report's row names it
  std::string_view unit;
  Better better;
  std::optional<double> (*read)(const RunMetrics& m);  // none where metrics.json has null
};

std::span<const MetricInfo> headline_metrics();
// The entry at `path`, or nullptr.
const MetricInfo* find_metric(std::string_view path);

}  // namespace magnav
