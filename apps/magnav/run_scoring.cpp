#include "apps/magnav/run_scoring.hpp"

#include "analysis/analyze.hpp"
#include "analysis/report.hpp"
#include "core/error.hpp"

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

}  // namespace magnav::cli
