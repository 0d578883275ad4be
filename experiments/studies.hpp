// Studies beyond the paper, each a sweep over one scenario field on the paper's runs:
// light (where does each modality break as the spotlight brightens?), air gap (how far
// can the array sit from the strip, with which strip and estimator?), speed (where does
// each first fail the corners?), scheduling (what does the dual-core split buy as
// navigation grows slower?) and auto-tuned steering. Each gives its curves, the panels a
// figure of it shows, and a Markdown summary; drawing them is the paper layer's job.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace magnav::experiments {

// One curve: per x, a value of each series ("completion", a metric's path, or the tuning
// study's "best" and "f"). `color` is an index into the plots' colour cycle (0 blue,
// 1 orange, 2 green, 3 red, 4 purple, as matplotlib's C0..C4).
struct StudyCurve {
  std::string name;
  int color = 0;
  std::vector<double> x;
  std::map<std::string, std::vector<double>> series;
};

struct StudyPanel {
  std::string series;  // a key of StudyCurve::series
  std::string label;
};

struct StudyResult {
  std::string folder;  // below the studies' output folder: "lux", "air-gap", ...
  std::string title, x_label;
  bool log_x = false;
  std::vector<StudyCurve> curves;
  std::vector<StudyPanel> panels;
  std::string summary_md;
  std::map<std::string, std::string> files;  // more outputs: path below the folder -> contents
};

struct StudyOptions {
  std::string scenarios = "scenarios";  // folder with paper-magnetic.json, paper-ir.json, tracks/
  std::string out = "out/studies";      // where the sweeps keep their resume caches
  int seeds = 30;
  int jobs = 2;
  std::function<void(const std::string&)> log;  // progress lines
};

StudyResult light_study(const StudyOptions& o);
StudyResult air_gap_study(const StudyOptions& o);
StudyResult speed_study(const StudyOptions& o);
StudyResult scheduling_study(const StudyOptions& o);
StudyResult tune_study(const StudyOptions& o);
// Adaptive steering (adaptive_study.cpp): fixed, offline-tuned and speed-scheduled gains on
// held-out cases.
StudyResult adaptive_steering_study(const StudyOptions& o);
// The firmware's kp, the speed and the error over one speed-step run, fixed and scheduled.
StudyResult adaptive_gains_study(const StudyOptions& o);

// First x at which completion falls through 50 %, interpolated (in log10 x if asked);
// < 0: never.
double half_completion_x(const StudyCurve& c, bool log_x);

}  // namespace magnav::experiments
