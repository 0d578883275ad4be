// The paper's jobs as library calls: `magnav figures` (the main job), `magnav video` of a
// run folder, `magnav studies` and `magnav validate`.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "render/video.hpp"

namespace magnav::paper {

using Log = std::function<void(const std::string&)>;

struct FiguresJob {
  std::string scenarios = "scenarios";  // paper-magnetic.json, paper-ir.json
  std::string out = "out";
  bool videos = true;
  int video_width = 960, video_height = 540;
  double fps = 25;
};

// Simulates the paper's two runs (and the magnetic one on a single core, for Fig. 8) and
// writes runs/, table1/, figures/ and videos/ below `out`. Returns Table I as Markdown.
// Everything that can fail for want of a font or OpenGL fails before a file is written.
std::string run_figures_job(const FiguresJob& job, const Log& log);

struct RunVideoJob {
  std::string run_dir;  // a folder written by simulate or figures
  std::string out;      // .mp4 (.avi when only Motion-JPEG is available)
  render::VideoOptions video;
  int msaa = 4;  // samples per pixel of the context it is drawn in
};

// Returns "PATH: N frames of WxH at F fps, CODEC".
std::string run_video_job(const RunVideoJob& job, const Log& log);

struct StudiesJob {
  std::string scenarios = "scenarios";
  std::string out = "out/studies";
  int seeds = 30;
  int jobs = 2;
};

// Every study's figure (PNG + SVG), summary.md and extra files below `out`; returns the
// summaries.
std::vector<std::string> run_studies_job(const StudiesJob& job, const Log& log);

struct ValidateJob {
  std::string spec = "scenarios/validation/paper-validation.json";
  std::string scenarios = "scenarios";  // where Table I's columns' scenarios are
  std::string out = "out/validation";
  std::size_t samples = 0;       // 0: the spec's
  std::size_t trajectories = 0;  // Morris trajectories; 0: the spec's
  int jobs = 2;
};

// Table I as a prediction: validation.json, validation.md, samples.csv and the figures
// validation-bands and validation-sensitivity (PNG + SVG) below `out`. Returns the Markdown.
std::string run_validate_job(const ValidateJob& job, const Log& log);

}  // namespace magnav::paper
