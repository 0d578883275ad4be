// `magnav analyze --figures` and `magnav video LOG.csv --track T`: figures and videos of
// logged runs, straight from the analysis to the renderer.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "render/video.hpp"
#include "views/figure_request.hpp"

#include "reporting/analyze_job.hpp"
#include "reporting/html_report.hpp"

namespace magnav::views {

using Log = std::function<void(const std::string&)>;

// The analyze job, then (with --out) each run's figures beside its metrics.json and, for
// several runs, comparison-*.png/svg in the output folder. Checks that the figures can be
// drawn (a font, the logs' columns) before anything is written.
AnalyzeResult run_analyze_with_figures(const AnalyzeJob& job, const FigureRequest& figures, const Log& log);

struct LogVideoJob {
  std::string log, track, out;
  std::vector<std::pair<std::string, std::string>> renames;
  render::VideoOptions video;
  int msaa = 4;  // samples per pixel of the context it is drawn in
  double steps_per_rev = 3200;
};

// Returns "PATH: N frames of WxH at F fps, CODEC".
std::string run_log_video_job(const LogVideoJob& job, const Log& log);

// The figures of a run its folder lacks (magnav report of a folder simulate wrote, or of
// an analysis without --figures): its log analysed anew along its track, through
// analyze_run, with the options and channel its metrics.json records, each figure it can
// have drawn as an SVG document (ReportJob::draw_figures).
std::vector<ReportFigure> draw_report_figures(const ReportRun& run);

}  // namespace magnav::views
