// `magnav analyze --figures` and `magnav video LOG.csv --track T`: figures and videos of
// logged runs, straight from the analysis to the renderer.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "render/video.hpp"

#include "analysis/analyze_job.hpp"

namespace magnav::views {

using Log = std::function<void(const std::string&)>;

// Which figures: every one the logs allow (a figure a log cannot have is skipped and said
// so), or the ones named ("error-vs-distance", "overlay", "pitch"), each required.
struct FigureRequest {
  bool all = false;
  std::vector<std::string> names;
  bool any() const { return all || !names.empty(); }
};

// The analyze job, then (with --out) each run's figures beside its metrics.json and, for
// several runs, comparison-*.png/svg in the output folder. Checks that the figures can be
// drawn (a font, the logs' columns) before anything is written.
AnalyzeResult run_analyze_with_figures(const AnalyzeJob& job, const FigureRequest& figures, const Log& log);

struct LogVideoJob {
  std::string log, track, out;
  std::vector<std::pair<std::string, std::string>> renames;
  int width = 1280, height = 720;
  double fps = 30;
  render::VideoView view = render::VideoView::chase;
  double pitch_scale = 1.0;  // the pitch drawn this many times the logged one
  double max_seconds = 0;
  int msaa = 4;
  double steps_per_rev = 3200;
};

// Returns "PATH: N frames of WxH at F fps, CODEC".
std::string run_log_video_job(const LogVideoJob& job, const Log& log);

}  // namespace magnav::views
