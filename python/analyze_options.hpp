// magnav.analyze's keyword options: the CLI's `magnav analyze` options under Python names
// (--lost-threshold-mm -> lost_threshold_mm), read from a JSON object with the same bounds,
// every unknown key refused (tests/python checks the two lists against each other).
#pragma once

#include <nlohmann/json.hpp>

#include "analysis/analyze.hpp"
#include "core/segment_rule.hpp"
#include "core/track_points.hpp"

namespace magnav::python {

struct AnalyzeOptions {
  AnalysisOptions analysis;
  SegmentRule segments;
  CourseOptions course;  // closed=, line_width_mm=
};

// Throws InputError "magnav.analyze: /KEY: what is wrong".
AnalyzeOptions analyze_options_from_json(const nlohmann::json& options);

}  // namespace magnav::python
