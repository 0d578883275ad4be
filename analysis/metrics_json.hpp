// metrics.json, both ways. The fields are listed in docs/analysis.md ("metrics.json").
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "analysis/metrics.hpp"
#include "analysis/report.hpp"

namespace magnav {

// 3: weighting (time | distance), outside.too_fast, projection, regions_from and
// segment_rule, segments' shapes, the alignment's speed gate and the distance loss rule.
inline constexpr int kMetricsSchemaVersion = 3;

nlohmann::json metrics_to_json(const RunMetrics& m, const RunInputs& inputs);

// metrics.json read back (a sweep's resume cache, a baseline): the inverse of
// metrics_to_json over what it writes, so that metrics_to_json(metrics_from_json(j)) == j.
// What metrics.json leaves out comes back empty: per-kind IAE and the second channel's
// segments and laps. Throws InputError naming `source` and the JSON path.
RunMetrics metrics_from_json(const nlohmann::json& j, const std::string& source, RunInputs* inputs = nullptr);

}  // namespace magnav
