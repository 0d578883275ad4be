// The paper's figures, drawn from simulated runs through the same code paths users run:
// the sensor and estimator models (fig5), the track file (fig6), simulator traces (fig8),
// rendered frames and aligned telemetry (fig9, fig10), the analysis (table1), and the
// paths (trajectories). Each figure is drawn once per back-end, PNG and SVG.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/align.hpp"
#include "analysis/metrics.hpp"
#include "analysis/report.hpp"
#include "render/canvas.hpp"
#include "render/offscreen_gl.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace magnav::render {

struct RunData {
  sim::Scenario scenario;
  sim::RunResult run;
  AlignedRun aligned;  // s and true error per sample, from the analysis
  RunMetrics metrics;
};

// Writes NAME.png and NAME.svg into `dir` (atomically), drawing with `draw` on each.
void write_figure(const std::string& dir, const std::string& name, int w, int h, const std::shared_ptr<Font>& font,
                  const std::function<void(Canvas&)>& draw);

void draw_fig5_hall_array(Canvas& c, const sim::Scenario& magnetic);
void draw_fig6_track(Canvas& c, const Track& track);
void draw_fig8_timeline(Canvas& c, const sim::Trace& dual, const sim::Trace& single, int64_t window_start_us);
// `frames` are filmstrip images with their captions.
void draw_run_figure(Canvas& c, const RunData& run, const std::vector<std::pair<cv::Mat, std::string>>& frames,
                     bool ir, double y_limit_mm);
void draw_trajectories(Canvas& c, const Track& track, const std::vector<const RunData*>& runs,
                       const std::vector<std::string>& names);
void draw_table(Canvas& c, const ResultsTable& table);

// Filmstrip frames: the robot from above, centred on it, at the samples nearest to `s_mm`.
std::vector<std::pair<cv::Mat, std::string>> filmstrip(OffscreenGl& gl, const RunData& run, const std::vector<double>& s_mm,
                                                       bool magnetic, int frame_px);

}  // namespace magnav::render
