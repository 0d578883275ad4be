// CI gates over metrics.json: every limit's result, and a comparison with a baseline run's
// metrics (e.g. main's), as JUnit XML (one testcase per limit and per compared figure, as
// GitLab, Jenkins and GitHub test reporters read it) and as a Markdown table for a job
// summary.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/limits.hpp"

namespace magnav {

struct LimitResult {
  Limit limit;
  nlohmann::json value;  // as measured
  std::string bound;     // "<= 3", ">= 0 and <= 10", "= completed"
  std::string failure;   // "" when it holds, else the violation
};

// One figure against the baseline's. Lower is better for errors and the pitch spread,
// higher for the distance, and the status may not fall from completed.
struct RegressionResult {
  std::string path;
  nlohmann::json baseline, value;
  std::optional<double> change_pct;  // (value - baseline) / |baseline|, where both are numbers
  std::string failure;               // "" when within the tolerance
};

struct CheckReport {
  std::string metrics_file, limits_file, baseline_file;
  double max_regression_pct = 0.0;
  std::vector<LimitResult> limits;
  std::vector<RegressionResult> regressions;
  std::size_t failures() const;
};

// Every limit evaluated. Throws InputError naming the limits file for a path the metrics
// do not have (a typo is not a pass).
std::vector<LimitResult> evaluate_limits(const nlohmann::json& metrics, const std::vector<Limit>& limits,
                                         const std::string& limits_source);

// One line per violation, e.g. "overall.rmse_mm = 3.4 > max 3".
std::vector<std::string> check_limits(const nlohmann::json& metrics, const std::vector<Limit>& limits,
                                      const std::string& limits_source);

// The figures compared with a baseline: the headline errors, the pitch spread, the
// distance and the status, and every limit's path; a figure worse by more than
// max_regression_pct fails, as does a window the run no longer reaches.
std::vector<RegressionResult> compare_with_baseline(const nlohmann::json& metrics, const nlohmann::json& baseline,
                                                    double max_regression_pct, const std::vector<Limit>& limits);

// One row per check, as the reports show it: a limit (with the baseline's figure at its
// path, when compared) or a figure compared with the baseline alone.
struct CheckRecord {
  std::string path;
  std::optional<std::string> limit;  // the bound ("<= 3"), for a limit
  nlohmann::json value, baseline;    // as measured, and the baseline's (null where there is none)
  bool compared = false;             // the figure was compared with a baseline
  std::optional<double> change_pct;  // against the baseline, where both are numbers
  bool ok = true;
  std::string failure;  // "" when it holds
};
std::vector<CheckRecord> check_records(const CheckReport& r);
// The same as the reports print them: "—" where there is none.
struct CheckRow {
  std::string path, limit, value, baseline, change;
  bool ok = true;
  std::string failure;
};
std::vector<CheckRow> check_rows(const CheckReport& r);
// "12 limits hold, no figure worse than the baseline by more than 5 %." or "2 of 14 checks."
std::string check_summary(const CheckReport& r);

std::string check_report_junit(const CheckReport& r);
std::string check_report_markdown(const CheckReport& r);

}  // namespace magnav
