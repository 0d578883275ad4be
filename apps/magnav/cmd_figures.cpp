// magnav figures: the main job. Simulates the paper's two runs and writes every figure
// software can make of the paper (PNG and SVG), Table I, the runs and their videos.
// magnav video RUN_DIR --out FILE.mp4: a video of one run written by simulate or figures.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/analyze.hpp"
#include "apps/magnav/commands.hpp"
#include "apps/magnav/field_options.hpp"
#include "apps/magnav/render_forwarding.hpp"
#include "core/error.hpp"
#include "paper/jobs.hpp"
#include "views/jobs.hpp"

namespace magnav::cli {

namespace {

// "WIDTHxHEIGHT", even, 64..4096.
std::pair<int, int> parse_size(const std::string& option, const std::string& s) {
  const auto x = s.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument(s);
    const int w = std::stoi(s.substr(0, x)), h = std::stoi(s.substr(x + 1));
    if (w < 64 || h < 64 || w > 4096 || h > 4096 || w % 2 || h % 2) throw std::out_of_range(s);
    return {w, h};
  } catch (const std::exception&) {
    throw InputError(option + ": expected WIDTHxHEIGHT, even, 64..4096 (got \"" + s + "\")");
  }
}

struct FiguresArgs {
  paper::FiguresJob job;
  std::string size = "960x540";
  bool no_videos = false;
};

struct VideoArgs {
  paper::RunVideoJob job;
  std::string size = "1280x720";
  std::string view = "chase";
  std::string track;
  std::vector<std::string> renames;
  double steps_per_rev = 3200;
};

render::VideoView view_of(const std::string& word) {
  render::VideoView view = render::VideoView::chase;
  render::parse_video_view(word, view);  // the option's check admits only the names it knows
  return view;
}

// A run folder of simulate/figures, or a robot's log (a CSV file) on a track.
int run_video(const VideoArgs& v) {
  const auto [w, h] = parse_size("--size", v.size);
  if (std::filesystem::is_regular_file(v.job.run_dir)) {
    views::LogVideoJob job;
    job.log = v.job.run_dir, job.track = v.track, job.out = v.job.out;
    for (const std::string& r : v.renames) job.renames.push_back(parse_rename(r));
    job.video = v.job.video, job.msaa = v.job.msaa, job.steps_per_rev = v.steps_per_rev;
    job.video.width = w, job.video.height = h, job.video.view = view_of(v.view);
    std::printf("%s\n", views::run_log_video_job(job, log_to_stderr).c_str());
    return 0;
  }
  paper::RunVideoJob job = v.job;
  job.video.width = w, job.video.height = h, job.video.view = view_of(v.view);
  std::printf("%s\n", paper::run_video_job(job, log_to_stderr).c_str());
  return 0;
}

}  // namespace

void add_figures_commands(CLI::App& app, Action& action) {
  auto f = std::make_shared<FiguresArgs>();
  CLI::App* c = app.add_subcommand("figures", render_verb_description("figures"));
  c->add_option("--scenarios", f->job.scenarios, "folder with paper-magnetic.json and paper-ir.json")
      ->capture_default_str();
  c->add_option("--out", f->job.out, "output folder")->capture_default_str();
  c->add_flag("--no-videos", f->no_videos, "skip the videos");
  c->add_option("--video-size", f->size, "video frame size, WIDTHxHEIGHT")->capture_default_str();
  c->add_option("--fps", f->job.fps, "video frame rate")->check(CLI::Range(1.0, 120.0))->capture_default_str();
  c->callback([&action, f] {
    action = [f] {
      paper::FiguresJob job = f->job;
      job.videos = !f->no_videos;
      std::tie(job.video_width, job.video_height) = parse_size("--video-size", f->size);
      std::printf("%s", paper::run_figures_job(job, log_to_stderr).c_str());
      return 0;
    };
  });

  auto v = std::make_shared<VideoArgs>();
  CLI::App* vc = app.add_subcommand("video", render_verb_description("video"));
  vc->add_option("RUN", v->job.run_dir, "folder with telemetry.csv and metrics.json, or a log (CSV) with --track")
      ->required();
  vc->add_option("--track", v->track, "for a log: the track JSON (or CSV of points) it was driven on");
  vc->add_option("--rename", v->renames, "for a log: NEW=OLD, read its column OLD as NEW (repeat)");
  vc->add_option("--steps-per-rev", v->steps_per_rev,
                 "for a log with v_left_sps/v_right_sps: microsteps per wheel revolution")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  vc->add_option("--out", v->job.out, "video file (.mp4; .avi if only MJPG is available)")->required();
  vc->add_option("--size", v->size, "WIDTHxHEIGHT")->capture_default_str();
  vc->add_option("--fps", v->job.video.fps, "frames per second")->check(CLI::Range(1.0, 120.0))->capture_default_str();
  vc->add_option(
        "--view", v->view,
        "chase (high behind the robot), follow (straight down over it) or overview (the whole track; also 'top')")
      ->check(CLI::IsMember({"chase", "follow", "overview", "top"}))
      ->capture_default_str();
  vc->add_option("--pitch-scale", v->job.video.pitch_scale,
                 "draw the body's pitch this many times the logged one (stated on screen)")
      ->check(CLI::Range(1.0, 30.0))
      ->capture_default_str();
  vc->add_option("--max-seconds", v->job.video.max_seconds, "stop after this much run time (0: whole run)")
      ->check(CLI::NonNegativeNumber);
  vc->add_option("--msaa", v->job.msaa,
                 "anti-aliasing samples per pixel; 1 renders ~3x faster on llvmpipe, with jagged edges")
      ->check(CLI::IsMember({1, 2, 4, 8}))
      ->capture_default_str();
  vc->callback([&action, v] { action = [v] { return run_video(*v); }; });
}

}  // namespace magnav::cli
