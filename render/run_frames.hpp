// A run replayed frame by frame, in two parts that several outputs can share: the scene
// (the robot at the sample in force at a time, seen from the options' camera, the path so
// far) and the HUD drawn over a frame of a given size (name, time, error, distance, line
// state, the error-against-distance inset). One render can so serve a run's own video and
// its panel in a comparison. Internal to render/.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "render/canvas.hpp"
#include "render/playback.hpp"
#include "render/scene.hpp"
#include "render/video.hpp"

namespace magnav::render {

class RunScene {
 public:
  // Throws std::runtime_error when the run has no pose to render.
  RunScene(OffscreenGl& gl, const RunPlayback& run, const VideoOptions& o);
  double end_s() const { return run_.t_s.back(); }
  // Moves to the last sample at or before `now`; returns its row.
  std::size_t advance_to(double now);
  // The scene at the current row, the size of the GL context.
  cv::Mat render();

 private:
  const RunPlayback& run_;
  SceneRenderer scene_;
  int w_, h_;
  VideoView view_;
  double pitch_scale_;
  Camera top_;
  std::vector<Vec2> trail_;
  std::size_t row_ = 0;
};

// The HUD's word on a sample's error: "error +1.2 mm"; without one, "past the end" where
// the sample lies at the end of an open line (a robot stopped beyond its route's end),
// else "off the line".
std::string hud_error_text(double error_mm, double s_mm, const Track& track);

class RunHud {
 public:
  // For frames of w x h pixels.
  RunHud(const RunPlayback& run, int w, int h, double pitch_scale, std::shared_ptr<Font> font);
  // Takes in the samples up to `row` (rows only grow).
  void catch_up(std::size_t row);
  void draw(cv::Mat& frame, double now) const;

 private:
  double hud_px() const;
  cv::Rect2d inset_box() const;
  cv::Rect2d inset_plot_frame() const;
  void add_inset_sample(double s, double e);
  void close_inset_column();
  void draw_line_state(Canvas& hud, double px) const;
  void draw_error_inset(Canvas& hud, double px) const;

  static constexpr long kNoColumn = std::numeric_limits<long>::min();
  const RunPlayback& run_;
  int w_, h_;
  double pitch_scale_;
  std::shared_ptr<Font> font_;
  std::size_t row_ = 0, taken_ = 0;
  // The error so far, per pixel column of the inset its lowest and highest sample.
  std::vector<double> inset_s_, inset_e_;
  double inset_max_ = 0.0;
  double inset_column_mm_ = 1.0;  // the track length one pixel column of the inset stands for
  long column_ = kNoColumn;
  std::array<double, 2> lo_{}, hi_{};  // (s, error) of the open column's extremes
};

}  // namespace magnav::render
