// magnav analyze: telemetry + track -> metrics.json per run and Table I.
// magnav check: metrics.json vs a limits file -> exit 0 (all hold) or 1 (violations).
// magnav report: run folders -> one self-contained HTML page.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis/report.hpp"
#include "apps/magnav/commands.hpp"
#include "apps/magnav/field_options.hpp"
#include "apps/magnav/render_forwarding.hpp"
#include "core/error.hpp"
#include "reporting/analyze_job.hpp"
#include "reporting/report_job.hpp"

namespace magnav::cli {

namespace {

struct AnalyzeArgs {
  AnalyzeJob job;
  std::vector<std::string> channels;  // once for all logs, or once per log
  bool report = false;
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
  if (!a.route.empty()) a.job.options.route.planned = route_names(a.route);
  for (const std::string& r : a.renames) a.job.options.renames.push_back(parse_rename(r));
  const auto error_channel_named = [](const std::string& c) {
    return c == "true" ? ErrorChannel::truth : c == "estimated" ? ErrorChannel::estimated : ErrorChannel::automatic;
  };
  if (a.channels.size() == 1) a.job.options.align.channel = error_channel_named(a.channels.front());
  if (a.channels.size() > 1) {
    for (const std::string& c : a.channels) a.job.channels.push_back(error_channel_named(c));
  }
  const auto log = [](const std::string& line) { log_to_stderr("analyze: " + line); };
  if (a.report && a.job.out.empty())
    throw InputError("--report: give --out DIR (the page is written to DIR/report.html)");
  if (a.report) a.figures.all = true;  // a report shows every figure the logs allow
  const bool drawing = a.figures.any();
  if (drawing && !with_figures) throw InputError("--figures: this magnav was built without the renderer");
  a.job.options.align.keep_pose = drawing;  // the projected points are only drawn
  const AnalyzeResult r = drawing ? with_figures(a.job, a.figures, log) : run_analyze_job(a.job, log);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    if (r.runs[i].route) log_to_stderr("analyze: " + a.job.logs[i] + ": scored along " + r.scored_along[i].name);
  }
  if (!a.job.out.empty()) log_to_stderr("analyze: wrote " + a.job.out);
  if (a.report) {
    ReportJob page;
    page.dirs = {a.job.out};
    page.out = a.job.out + "/report.html";
    run_report_job(page, log);
  }
  std::printf("%s", table_to_markdown(r.table).c_str());
  return 0;
}

int run_check(const CheckJob& job, const std::string& html) {
  const CheckReport r = run_check_job(job);
  if (!html.empty()) {
    ReportJob page;
    page.dirs = {std::filesystem::path(job.metrics).parent_path().string()};
    if (page.dirs.front().empty()) page.dirs.front() = ".";
    page.out = html;
    page.limits = job.limits;
    page.baseline = job.baseline;
    page.max_regression_pct = job.max_regression_pct;
    run_report_job(page, [](const std::string& line) { log_to_stderr("check: " + line); });
  }
  for (const LimitResult& l : r.limits) {
    if (!l.failure.empty()) std::printf("FAIL %s\n", l.failure.c_str());
  }
  for (const RegressionResult& g : r.regressions) {
    if (!g.failure.empty()) std::printf("FAIL %s\n", g.failure.c_str());
  }
  const std::string what =
      std::to_string(r.limits.size()) + " limits" +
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
  CLI::App* an = app.add_subcommand("analyze", "Deviation per track segment, Table I and metrics.json from telemetry");
  an->add_option("LOGS", a->job.logs,
                 "logs, one run each: telemetry CSVs, TUM trajectories, MCAP, db3 or ROS 1 bags, or rosbag2 folders")
      ->required()
      ->check(CLI::ExistingPath);
  an->add_option("--track", a->job.track, "track JSON file, or a CSV of points (x_mm,y_mm)")->required();
  an->add_option("--name", a->job.names, "column name in Table I, once per log (default: file name)");
  an->add_option("--out", a->job.out, "folder for metrics.json and table1.{md,csv,tex}");
  an->add_option(
        "--channel", a->channels,
        "error channel: true (ground truth), estimated (robot's), auto (default); once for all logs or once per log")
      ->check(CLI::IsMember({"auto", "true", "estimated"}));
  add_field_options(*an, analysis_option_fields(), a->job.options);
  an->add_option("--rename", a->renames, "NEW=OLD: read the log's column OLD as NEW (repeat), e.g. x_m=odom_x");
  const DrawingFlag(&draw)[3] = kAnalyzeDrawingFlags;  // --figures, --report, --figure: what magnav-render runs
  an->add_flag(draw[0].flag, a->figures.all, draw[0].help);
  an->add_flag(draw[1].flag, a->report, draw[1].help);
  an->add_option(draw[2].flag, a->figures.names, draw[2].help);
  an->add_option("--route", a->route,
                 "track with junctions: the branches the run was to take, in order (a,b; none: the main line); "
                 "a log without a pose is scored along it, one with a pose along the branches it drove");
  add_field_options(*an, segment_rule_fields(), a->job.segments);
  add_field_options(*an, course_option_fields(), a->job.course);
  an->callback([&action, a, figures] { action = [a, figures] { return run_analyze(*a, figures); }; });

  auto c = std::make_shared<CheckJob>();
  auto html = std::make_shared<std::string>();
  CLI::App* ck =
      app.add_subcommand("check", "Check metrics.json against limits and/or a baseline; exit 1 on any failure");
  ck->add_option("METRICS", c->metrics, "metrics.json from analyze or simulate")->required();
  ck->add_option("--limits", c->limits, "limits JSON file");
  ck->add_option("--baseline", c->baseline,
                 "a reference run's metrics.json (e.g. main's): fail on figures that got worse");
  ck->add_option("--max-regression-pct", c->max_regression_pct, "with --baseline: how much worse a figure may be, %")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  ck->add_option("--junit", c->junit, "write a JUnit XML report (one testcase per check)");
  ck->add_option("--markdown", c->markdown, "write a Markdown table of every check (for a CI job summary)");
  ck->add_option("--html", *html,
                 "write the run's HTML report (its folder's figures and tables) with every check shown");
  ck->callback([&action, c, html] { action = [c, html] { return run_check(*c, *html); }; });
}

void add_report_command(CLI::App& app, Action& action, ReportFigureDrawer draw_figures) {
  auto job = std::make_shared<ReportJob>();
  job->draw_figures = std::move(draw_figures);
  CLI::App* rp = app.add_subcommand(
      "report", "One self-contained HTML page of one run or a comparison of several, from their folders");
  rp->add_option("RUN_DIRS", job->dirs,
                 "folders magnav analyze --out or simulate --out wrote: one run's (with metrics.json), or several "
                 "logs' analysed together")
      ->required();
  rp->add_option("--out", job->out, "the page to write, e.g. report.html")->required();
  rp->add_option("--name", job->names, "a run's name on the page, once per run (default: its metrics.json's name)");
  rp->add_option("--title", job->title, "the page's title")->capture_default_str();
  rp->add_option("--limits", job->limits, "a limits file: each run's checks shown with ✓/✗ (as magnav check)");
  rp->add_option("--baseline", job->baseline, "a reference run's metrics.json: each run's figures compared with it");
  rp->add_option("--max-regression-pct", job->max_regression_pct, "with --baseline: how much worse a figure may be, %")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  rp->add_option("--video", job->videos, "a video to show (repeat), linked by its path from the page's folder");
  rp->add_flag("--embed-videos", job->embed_videos,
               "embed the videos in the page instead (a bigger, fully self-contained file)");
  rp->callback([&action, job] {
    action = [job] {
      run_report_job(*job, [](const std::string& line) { log_to_stderr("report: " + line); });
      return 0;
    };
  });
}

}  // namespace magnav::cli
