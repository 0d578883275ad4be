// magnav analyze: telemetry + track -> metrics.json per run and Table I.
// magnav check: metrics.json vs a limits file -> exit 0 (all hold) or 1 (violations).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "analysis/analyze_job.hpp"
#include "analysis/report.hpp"
#include "apps/magnav/commands.hpp"
#include "core/error.hpp"
#include "core/huge_pages.hpp"

namespace magnav::cli {

namespace {

struct AnalyzeArgs {
  AnalyzeJob job;
  std::string channel = "auto";
  std::vector<std::string> renames;
  std::string route;  // "a,b" or "none"; "" : no plan given
  views::FigureRequest figures;
};

// --route bypass,spur -> {bypass, spur}; --route none -> {} (the main line).
std::vector<std::string> route_names(const std::string& text) {
  std::vector<std::string> out;
  if (text == "none") return out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    const std::string name = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (name.empty()) throw InputError("--route " + text + ": expected branch names separated by commas, or none");
    out.push_back(name);
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

int run_analyze(AnalyzeArgs a, const AnalyzeWithFigures& with_figures) {
  reuse_freed_memory_for_big_buffers();
  for (const std::string& r : a.renames) a.job.options.renames.push_back(parse_rename(r));
  if (!a.route.empty()) a.job.options.route.planned = route_names(a.route);
  a.job.options.align.channel = a.channel == "true"        ? ErrorChannel::truth
                                : a.channel == "estimated" ? ErrorChannel::estimated
                                                           : ErrorChannel::automatic;
  const auto log = [](const std::string& line) { log_to_stderr("analyze: " + line); };
  const bool drawing = a.figures.any();
  if (drawing && !with_figures) throw InputError("--figures: this magnav was built without the renderer");
  a.job.options.align.keep_pose = drawing;  // the projected points are only drawn
  const AnalyzeResult r = drawing ? with_figures(a.job, a.figures, log) : run_analyze_job(a.job, log);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    if (r.runs[i].route) log_to_stderr("analyze: " + a.job.logs[i] + ": scored along " + r.scored_along[i].name);
  }
  if (!a.job.out.empty()) log_to_stderr("analyze: wrote " + a.job.out);
  std::printf("%s", table_to_markdown(r.table).c_str());
  return 0;
}

int run_check(const CheckJob& job) {
  const CheckReport r = run_check_job(job);
  for (const LimitResult& l : r.limits) {
    if (!l.failure.empty()) std::printf("FAIL %s\n", l.failure.c_str());
  }
  for (const RegressionResult& g : r.regressions) {
    if (!g.failure.empty()) std::printf("FAIL %s\n", g.failure.c_str());
  }
  const std::string what = std::to_string(r.limits.size()) + " limits" +
                           (job.baseline.empty() ? "" : " and " + std::to_string(r.regressions.size()) + " figures against the baseline");
  if (r.failures() == 0) {
    std::printf("check: all %s hold for %s\n", what.c_str(), job.metrics.c_str());
    return 0;
  }
  std::printf("check: %zu failed of %s for %s\n", r.failures(), what.c_str(), job.metrics.c_str());
  return 1;
}

}  // namespace

void add_analyze_commands(CLI::App& app, Action& action, AnalyzeWithFigures figures) {
  auto a = std::make_shared<AnalyzeArgs>();
  MetricsOptions& m = a->job.options.metrics;
  AlignOptions& al = a->job.options.align;
  CLI::App* an = app.add_subcommand("analyze", "Deviation per track segment, Table I and metrics.json from telemetry");
  an->add_option("LOGS", a->job.logs, "telemetry CSV files (one run each)")->required()->check(CLI::ExistingFile);
  an->add_option("--track", a->job.track, "track JSON file, or a CSV of points (x_mm,y_mm)")->required();
  an->add_option("--name", a->job.names, "column name in Table I, once per log (default: file name)");
  an->add_option("--out", a->job.out, "folder for metrics.json and table1.{md,csv,tex}");
  an->add_option("--channel", a->channel, "error channel: true (ground truth), estimated (robot's), auto")
      ->check(CLI::IsMember({"auto", "true", "estimated"}))
      ->capture_default_str();
  an->add_option("--lost-threshold-mm", m.end.lost_threshold_mm, "|e_true| beyond which the line is lost")
      ->check(CLI::PositiveNumber)->capture_default_str();
  an->add_option("--lost-time-s", m.end.lost_time_s, "how long the line must be lost to end the run")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  an->add_option("--lost-distance-mm", m.lost_distance_mm, "a log without a clock: over how much travel the line must be lost to end the run")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  an->add_option("--fall-deg", m.end.fall_deg, "|pitch| beyond which the robot fell")
      ->check(CLI::PositiveNumber)->capture_default_str();
  an->add_option("--steady-skip-mm", m.steady_skip_mm, "curve steady state starts this far into the curve")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  an->add_option("--completion-tolerance-mm", m.completion_tolerance_mm, "an open track counts as completed this close to its end")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  an->add_option("--distance-gate-mm", al.gate_distance_mm, "a sample farther than this from the line is off it (not scored)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  an->add_option("--heading-gate-deg", al.gate_heading_deg, "a heading this far off the line's is against it (not scored)")
      ->check(CLI::Range(0.0, 180.0))->capture_default_str();
  an->add_option("--start-distance-mm", al.start_distance_mm, "open track: the log's first pose at most this far from its start")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  an->add_option("--t-start", al.t_start_s, "leave out the samples before this time (s)");
  an->add_option("--t-end", al.t_end_s, "leave out the samples after this time (s)");
  an->add_option("--rename", a->renames, "NEW=OLD: read the log's column OLD as NEW (repeat), e.g. x_m=odom_x");
  an->add_flag("--figures", a->figures.all, "with --out: every figure the logs allow (error-vs-distance, overlay, pitch), PNG + SVG");
  an->add_option("--figure", a->figures.names, "with --out: this figure, required of every log (repeat): error-vs-distance, overlay, pitch");
  an->add_option("--route", a->route,
                 "track with junctions: the branches the run was to take, in order (a,b; none: the main line); "
                 "a log without a pose is scored along it, one with a pose along the branches it drove");
  an->add_option("--route-end-tag", a->job.options.route.end_tag, "track with junctions: the route ends at this tag (a stop)")
      ->check(CLI::PositiveNumber);
  an->add_option("--sensor-lead-mm", al.sensor_lead_mm, "added to s_odom_mm for logs without a pose")
      ->capture_default_str();
  an->add_option("--max-speed-mm-s", al.max_speed_mm_s,
                 "a pose whose closest point lies farther along the line than this speed (plus 50 mm) allows since the last "
                 "one is too_fast (not scored)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  add_segment_options(*an, a->job.segments);
  an->callback([&action, a, figures] { action = [a, figures] { return run_analyze(*a, figures); }; });

  auto c = std::make_shared<CheckJob>();
  CLI::App* ck = app.add_subcommand("check", "Check metrics.json against limits and/or a baseline; exit 1 on any failure");
  ck->add_option("METRICS", c->metrics, "metrics.json from analyze or simulate")->required();
  ck->add_option("--limits", c->limits, "limits JSON file");
  ck->add_option("--baseline", c->baseline, "a reference run's metrics.json (e.g. main's): fail on figures that got worse");
  ck->add_option("--max-regression-pct", c->max_regression_pct, "with --baseline: how much worse a figure may be, %")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  ck->add_option("--junit", c->junit, "write a JUnit XML report (one testcase per check)");
  ck->add_option("--markdown", c->markdown, "write a Markdown table of every check (for a CI job summary)");
  ck->callback([&action, c] { action = [c] { return run_check(*c); }; });
}

}  // namespace magnav::cli
