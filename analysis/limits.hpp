// CI gates: a limits file lists metric paths with bounds (check_report.hpp evaluates them).
//
//   {"limits": [{"path": "status", "equals": "completed"},
//               {"path": "overall.rmse_mm", "max": 3.0},
//               {"path": "by_kind.turn90.max_abs_mm", "min": 0, "max": 10}]}
//
// A path is dotted ("segments.2.rmse_mm") or a JSON pointer ("/segments/2/rmse_mm").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace magnav {

struct Limit {
  std::string path;
  std::optional<double> min, max;
  std::optional<std::string> equals;
};

// Throws InputError (naming the file and JSON path) on a malformed limits file.
std::vector<Limit> limits_from_json(const nlohmann::json& doc, const std::string& source);

}  // namespace magnav
