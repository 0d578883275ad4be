#include "analysis/check_report.hpp"

#include "analysis/metric_registry.hpp"
#include "core/run_status.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json_path.hpp"

namespace magnav {

namespace {

std::string show(double v) { return number_text(v); }

std::string show(const nlohmann::json& v) {
  if (v.is_number()) return number_text(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "null";
  return v.dump();
}

std::string bound_text(const Limit& l) {
  std::string b;
  if (l.equals) b = "= " + *l.equals;
  if (l.min) b += (b.empty() ? "" : " and ") + std::string(">= ") + show(*l.min);
  if (l.max) b += (b.empty() ? "" : " and ") + std::string("<= ") + show(*l.max);
  return b;
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

RegressionResult compare_figure(const nlohmann::json& metrics, const nlohmann::json& baseline, const std::string& path,
                                Better better, double max_pct) {
  RegressionResult r;
  r.path = path;
  const nlohmann::json* now = json_at(metrics, path);
  const nlohmann::json* was = json_at(baseline, path);
  r.value = now ? *now : nlohmann::json();
  r.baseline = was ? *was : nlohmann::json();
  if (r.value.is_number() && r.baseline.is_number()) {
    const double a = r.baseline.get<double>(), b = r.value.get<double>();
    const double worse = better == Better::lower ? b - a : a - b;
    if (a != 0.0) r.change_pct = 100.0 * (b - a) / std::abs(a);
    const double allowed = std::abs(a) * max_pct / 100.0 + 1e-9;
    if (worse > allowed) {
      r.failure = path + " = " + show(b) + (a != 0.0 ? format(" (%+.1f %%)", *r.change_pct) : std::string()) +
                  ", worse than the baseline's " + show(a) + " by more than " + show(max_pct) + " %";
    }
  } else if (r.baseline.is_number() && r.value.is_null()) {
    r.failure = path + " = null, the baseline had " + show(r.baseline) + ": the run no longer reaches it";
  }
  return r;
}

}  // namespace

std::size_t CheckReport::failures() const {
  std::size_t n = 0;
  for (const LimitResult& l : limits) n += !l.failure.empty();
  for (const RegressionResult& r : regressions) n += !r.failure.empty();
  return n;
}

std::vector<LimitResult> evaluate_limits(const nlohmann::json& metrics, const std::vector<Limit>& limits,
                                         const std::string& source) {
  std::vector<LimitResult> out;
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const Limit& l = limits[i];
    const nlohmann::json* found = json_at(metrics, l.path);
    if (!found)
      throw InputError(source + ": /limits/" + std::to_string(i) + "/path: the metrics have no \"" + l.path + "\"");
    LimitResult r{l, *found, bound_text(l), ""};
    const nlohmann::json& v = *found;
    std::vector<std::string> why;
    if (l.equals && (!v.is_string() || v.get<std::string>() != *l.equals)) {
      why.push_back(l.path + " = " + v.dump() + ", expected \"" + *l.equals + "\"");
    }
    if (l.min || l.max) {
      if (v.is_null()) {
        // A figure in seconds (units are in the names: the IAE's mm_s, a duration's or a
        // span's _s) is null for a log without a clock, weighted by distance; any other
        // null is a window the run never reached.
        const bool in_seconds = l.path.size() >= 2 && l.path.compare(l.path.size() - 2, 2, "_s") == 0;
        const bool no_clock = in_seconds && metrics.is_object() && metrics.value("weighting", "") == "distance";
        why.push_back(l.path + (no_clock
                                    ? " = null (a figure of time, and the log has no clock: it is weighted by distance)"
                                    : " = null (the run never reached it)"));
      } else if (!v.is_number()) {
        why.push_back(l.path + " = " + v.dump() + " is not a number");
      } else {
        const double d = v.get<double>();
        if (l.min && d < *l.min) why.push_back(l.path + " = " + show(d) + " < min " + show(*l.min));
        if (l.max && d > *l.max) why.push_back(l.path + " = " + show(d) + " > max " + show(*l.max));
      }
    }
    for (const std::string& w : why) r.failure += (r.failure.empty() ? "" : "; ") + w;
    out.push_back(r);
  }
  return out;
}

std::vector<std::string> check_limits(const nlohmann::json& metrics, const std::vector<Limit>& limits,
                                      const std::string& source) {
  std::vector<std::string> violations;
  for (const LimitResult& r : evaluate_limits(metrics, limits, source)) {
    if (r.failure.empty()) continue;
    // One line per broken bound.
    std::size_t start = 0;
    while (true) {
      const auto semi = r.failure.find("; ", start);
      violations.push_back(r.failure.substr(start, semi == std::string::npos ? std::string::npos : semi - start));
      if (semi == std::string::npos) break;
      start = semi + 2;
    }
  }
  return violations;
}

std::vector<RegressionResult> compare_with_baseline(const nlohmann::json& metrics, const nlohmann::json& baseline,
                                                    double max_pct, const std::vector<Limit>& limits) {
  std::vector<RegressionResult> out;
  std::vector<std::string> seen;
  // The headline figures (metric_registry.hpp), then any other figure a limit names.
  for (const MetricInfo& f : headline_metrics()) {
    out.push_back(compare_figure(metrics, baseline, std::string(f.path), f.better, max_pct));
    seen.emplace_back(f.path);
  }
  for (const Limit& l : limits) {
    if (l.equals || std::find(seen.begin(), seen.end(), l.path) != seen.end()) continue;
    seen.push_back(l.path);
    out.push_back(compare_figure(metrics, baseline, l.path, l.max ? Better::lower : Better::higher, max_pct));
  }
  // The status may not fall from completed.
  RegressionResult st;
  st.path = "status";
  st.value = metrics.value("status", nlohmann::json());
  st.baseline = baseline.value("status", nlohmann::json());
  const auto status_of = [](const nlohmann::json& v) {
    return v.is_string() ? run_status_from_name(v.get<std::string>()) : std::nullopt;
  };
  if (status_of(st.baseline) == RunStatus::completed && status_of(st.value) != RunStatus::completed) {
    st.failure = "status = " + show(st.value) + ", the baseline completed";
  }
  out.push_back(st);
  return out;
}

std::string check_report_junit(const CheckReport& r) {
  std::size_t limit_fail = 0, base_fail = 0;
  for (const LimitResult& l : r.limits) limit_fail += !l.failure.empty();
  for (const RegressionResult& g : r.regressions) base_fail += !g.failure.empty();
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"magnav check\" tests=\"" + std::to_string(r.limits.size() + r.regressions.size()) +
       "\" failures=\"" + std::to_string(limit_fail + base_fail) + "\">\n";
  if (!r.limits_file.empty()) {
    x += "  <testsuite name=\"" + markup_escape("limits " + r.limits_file + " on " + r.metrics_file) + "\" tests=\"" +
         std::to_string(r.limits.size()) + "\" failures=\"" + std::to_string(limit_fail) + "\" errors=\"0\">\n";
    for (const LimitResult& l : r.limits) {
      x += "    <testcase classname=\"magnav.limits\" name=\"" + markup_escape(l.limit.path + " " + l.bound) + "\"";
      if (l.failure.empty()) {
        x += "/>\n";
      } else {
        x += ">\n      <failure type=\"limit\" message=\"" + markup_escape(l.failure) + "\">" +
             markup_escape("measured " + show(l.value) + ", limit " + l.bound) + "</failure>\n    </testcase>\n";
      }
    }
    x += "  </testsuite>\n";
  }
  if (!r.baseline_file.empty()) {
    x += "  <testsuite name=\"" +
         markup_escape("baseline " + r.baseline_file + " (max " + show(r.max_regression_pct) + " % worse)") +
         "\" tests=\"" + std::to_string(r.regressions.size()) + "\" failures=\"" + std::to_string(base_fail) +
         "\" errors=\"0\">\n";
    for (const RegressionResult& g : r.regressions) {
      x += "    <testcase classname=\"magnav.baseline\" name=\"" + markup_escape(g.path) + "\"";
      if (g.failure.empty()) {
        x += "/>\n";
      } else {
        x += ">\n      <failure type=\"regression\" message=\"" + markup_escape(g.failure) + "\">" +
             markup_escape("measured " + show(g.value) + ", baseline " + show(g.baseline)) +
             "</failure>\n    </testcase>\n";
      }
    }
    x += "  </testsuite>\n";
  }
  x += "</testsuites>\n";
  return x;
}

std::vector<CheckRecord> check_records(const CheckReport& r) {
  std::vector<CheckRecord> rows;
  const auto compared = [&](const std::string& path) -> const RegressionResult* {
    const RegressionResult* g = nullptr;
    for (const RegressionResult& c : r.regressions) {
      if (c.path == path) g = &c;
    }
    return g;
  };
  std::vector<std::string> listed;
  for (const LimitResult& l : r.limits) {
    const RegressionResult* g = compared(l.limit.path);
    std::string failure = l.failure;
    if (g && !g->failure.empty()) failure += (failure.empty() ? "" : "; ") + g->failure;
    rows.push_back({l.limit.path, l.bound, l.value, g ? g->baseline : nlohmann::json(), g != nullptr,
                    g ? g->change_pct : std::nullopt, failure.empty(), failure});
    listed.push_back(l.limit.path);
  }
  for (const RegressionResult& g : r.regressions) {
    if (std::find(listed.begin(), listed.end(), g.path) != listed.end()) continue;
    rows.push_back({g.path, std::nullopt, g.value, g.baseline, true, g.change_pct, g.failure.empty(), g.failure});
  }
  return rows;
}

std::vector<CheckRow> check_rows(const CheckReport& r) {
  std::vector<CheckRow> rows;
  for (const CheckRecord& c : check_records(r)) {
    rows.push_back({c.path, c.limit.value_or("—"), show(c.value), c.compared ? show(c.baseline) : std::string("—"),
                    c.change_pct ? format("%+.1f %%", *c.change_pct) : std::string("—"), c.ok, c.failure});
  }
  return rows;
}

std::string check_summary(const CheckReport& r) {
  const std::size_t n = r.failures();
  if (n == 0) {
    return std::to_string(r.limits.size()) + " limits hold" +
           (r.baseline_file.empty()
                ? std::string()
                : ", no figure worse than the baseline by more than " + show(r.max_regression_pct) + " %") +
           ".";
  }
  return std::to_string(n) + " of " + std::to_string(r.limits.size() + r.regressions.size()) + " checks.";
}

std::string check_report_markdown(const CheckReport& r) {
  const bool base = !r.baseline_file.empty();
  std::string md = "### magnav check: " + md_escape(r.metrics_file) + "\n\n";
  md += base ? "| figure | limit | value | baseline | change | |\n|---|---|---|---|---|---|\n"
             : "| figure | limit | value | |\n|---|---|---|---|\n";
  for (const CheckRow& row : check_rows(r)) {
    md += "| `" + md_escape(row.path) + "` | " + md_escape(row.limit) + " | " + md_escape(row.value) + " | ";
    if (base) md += md_escape(row.baseline) + " | " + row.change + " | ";
    md += std::string(row.ok ? "✓" : "✗") + " |\n";
  }
  md += "\n";
  if (r.failures() == 0) {
    md += "**Passed**: " + check_summary(r) + "\n";
  } else {
    md += "**Failed**: " + check_summary(r) + "\n\n";
    for (const LimitResult& l : r.limits) {
      if (!l.failure.empty()) md += "- " + md_escape(l.failure) + "\n";
    }
    for (const RegressionResult& g : r.regressions) {
      if (!g.failure.empty()) md += "- " + md_escape(g.failure) + "\n";
    }
  }
  return md;
}

}  // namespace magnav
