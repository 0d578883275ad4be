// Videos of runs: frames rendered off-screen from telemetry (chase, follow or overview), a HUD
// with the error readout and progress, encoded with OpenCV's VideoWriter through FFmpeg.
// Codec: H.264 where the FFmpeg build has an encoder for it, else MPEG-4 part 2, else
// Motion-JPEG in .avi; the choice is reported. Every frame's size is checked, and the file
// is reopened afterwards to count its frames.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "render/offscreen_gl.hpp"
#include "render/playback.hpp"

namespace magnav::render {

// chase: high behind the robot; follow: straight down over the robot, 900 mm across;
// overview: straight down over the whole track, fixed.
enum class VideoView { chase, follow, overview };

struct VideoOptions {
  int width = 1280, height = 720;
  double fps = 30.0;
  VideoView view = VideoView::chase;
  double max_seconds = 0.0;  // > 0: stop after this much run time
  // The body's pitch drawn this many times the logged one (a balancing robot's degree or
  // two is invisible); the HUD says so when it is not 1.
  double pitch_scale = 1.0;
};

// "chase", "follow", "overview" (or "top", its old name) -> the view; false for another word.
bool parse_video_view(const std::string& word, VideoView& view);

struct VideoResult {
  std::string path;   // may end in .avi if only MJPG was available
  std::string codec;  // "H.264 (avc1)", "MPEG-4 (mp4v)" or "Motion-JPEG (MJPG)"
  int frames = 0;
};
// "PATH: N frames of WxH at F fps, CODEC": what the video commands print.
std::string video_summary(const VideoResult& written, const VideoOptions& options);

// Throws std::runtime_error when no codec opens or the written file does not read back.
VideoResult write_run_video(OffscreenGl& gl, const RunPlayback& run, const std::string& path,
                            const VideoOptions& options, const std::function<void(int, int)>& progress);

// A progress callback for the functions below that tells `log` (may be empty) about every
// tenth of the frames and the last, as "<what>: D/N frames".
std::function<void(int, int)> video_progress_every_tenth(const std::function<void(const std::string&)>& log,
                                                         const std::string& what);

// One run of a comparison, and what is written across it once it has ended ("" for
// nothing: it just stays on its last frame).
struct ComparisonPanel {
  const RunPlayback* run = nullptr;
  std::string end_banner;
};

// Runs side by side, synchronised on time, each with its own HUD, as long as the longest;
// a run that has ended stays on its last frame under its banner. `options` gives the whole
// frame; `gl` must be one panel's size (width / panels x height).
VideoResult write_comparison_video(OffscreenGl& gl, const std::vector<ComparisonPanel>& panels, const std::string& path,
                                   const VideoOptions& options, const std::function<void(int, int)>& progress);

// Each run's own video (as write_run_video writes it) and their comparison, in one pass
// that renders each run's scene once: a panel is the centre of its run's frame, which for
// the chase camera is the picture a panel-sized render gives. `gl` and `options` are a run
// video's size, the comparison is as wide (the panels split it); chase view only.
struct VideoSetResult {
  std::vector<VideoResult> runs;
  VideoResult comparison;
};
VideoSetResult write_run_videos_and_comparison(OffscreenGl& gl, const std::vector<ComparisonPanel>& panels,
                                               const std::vector<std::string>& run_paths,
                                               const std::string& comparison_path, const VideoOptions& options,
                                               const std::function<void(int, int)>& progress);

}  // namespace magnav::render
