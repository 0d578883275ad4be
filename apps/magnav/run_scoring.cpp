#include "apps/magnav/run_scoring.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/analyze.hpp"
#include "analysis/report.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/telemetry.hpp"
#include "sim/trace_json.hpp"

namespace magnav::cli {

ScoredRun score_run(const sim::RunResult& run, const sim::Scenario& sc, const std::string& telemetry_name) {
  ScoredRun out;
  AnalysisOptions opt;
  opt.metrics.lost_threshold_mm = sc.end.lost_threshold_mm;
  opt.metrics.lost_time_s = sc.end.lost_time_s;
  opt.metrics.fall_deg = sc.end.fall_deg;
  RunInputs inputs{sc.name, telemetry_name, sc.track_source};
  try {
    out.run_metrics = analyze_telemetry(run.telemetry, sc.track, opt, telemetry_name);
  } catch (const InputError&) {
    // Too little to align: report the simulator's verdict over an empty run.
    out.run_metrics = RunMetrics{};
    out.run_metrics.status = run.end_reason == "fell" ? "fell" : "track_lost";
    out.run_metrics.status_reason = "the run ended after " + std::to_string(run.telemetry.rows()) + " samples (" +
                                    run.end_reason + ")";
    out.run_metrics.track_length_mm = sc.track.length_mm;
    out.run_metrics.primary.channel = "true";
    AlignedRun empty;
    out.run_metrics.primary = compute_run_metrics(empty, sc.track, opt.metrics).primary;
  }
  out.metrics = metrics_to_json(out.run_metrics, inputs);
  out.metrics["simulation"] = {{"scenario", sc.source},
                               {"seed", sc.seed},
                               {"end_reason", run.end_reason},
                               {"duration_s", run.duration_s},
                               {"full_steps_lost", {run.full_steps_lost[0], run.full_steps_lost[1]}},
                               {"hall_calibrated", run.hall_calibrated},
                               {"max_balance_period_jitter_us", run.max_balance_period_jitter_us}};
  return out;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

const nlohmann::json* json_at(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* cur = &j;
  std::size_t start = 0;
  while (true) {
    const auto dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!cur->is_object() || !cur->contains(key)) return nullptr;
    cur = &(*cur)[key];
    if (dot == std::string::npos) return cur;
    start = dot + 1;
  }
}

ScoredRun write_run_folder(const std::string& dir, const sim::RunResult& run, const sim::Scenario& sc) {
  ScoredRun scored = score_run(run, sc, dir + "/telemetry.csv");
  write_telemetry_csv(dir + "/telemetry.csv", run.telemetry);
  write_file_atomically(dir + "/metrics.json", scored.metrics.dump(2) + "\n");
  write_file_atomically(dir + "/trace.json", sim::trace_to_json(run, sc).dump(1) + "\n");
  return scored;
}

}  // namespace magnav::cli
