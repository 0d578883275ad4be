#include "core/format.hpp"
#include "render/video.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "render/plot.hpp"
#include "render/scene.hpp"

namespace magnav::render {

namespace {

struct Codec {
  const char* fourcc;
  const char* name;
  const char* extension;
};

// The file being written: opened with the first codec FFmpeg has, frames checked for size,
// read back and counted before it is renamed into place; removed if abandoned.
class VideoFile {
 public:
  VideoFile(const std::string& path, double fps, cv::Size size) : size_(size) {
    const std::filesystem::path target(path);
    if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
    const Codec codecs[] = {{"avc1", "H.264 (avc1)", ".mp4"}, {"mp4v", "MPEG-4 (mp4v)", ".mp4"}, {"MJPG", "Motion-JPEG (MJPG)", ".avi"}};
    for (const Codec& c : codecs) {
      std::filesystem::path out = target;
      out.replace_extension(c.extension);
      tmp_ = out.string() + ".part" + c.extension;  // the container follows the extension
      writer_.open(tmp_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(c.fourcc[0], c.fourcc[1], c.fourcc[2], c.fourcc[3]), fps, size);
      if (writer_.isOpened()) {
        result_.path = out.string();
        result_.codec = c.name;
        return;
      }
      std::filesystem::remove(tmp_);
    }
    throw std::runtime_error(path + ": no video codec available (H.264, MPEG-4 or MJPG through FFmpeg)");
  }
  ~VideoFile() {
    if (!done_) {
      writer_.release();
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
    }
  }
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;

  void write(const cv::Mat& frame) {
    if (frame.cols != size_.width || frame.rows != size_.height || frame.type() != CV_8UC3) {
      throw std::runtime_error("frame of the wrong size");
    }
    writer_.write(frame);
    result_.frames++;
  }

  VideoResult finish() {
    writer_.release();
    cv::VideoCapture check(tmp_, cv::CAP_FFMPEG);
    int counted = 0;
    for (cv::Mat m; check.read(m); ++counted) {
      if (m.cols != size_.width || m.rows != size_.height) throw std::runtime_error(tmp_ + ": a frame reads back at the wrong size");
    }
    if (counted != result_.frames) {
      throw std::runtime_error(tmp_ + ": wrote " + std::to_string(result_.frames) + " frames, read back " + std::to_string(counted));
    }
    std::filesystem::rename(tmp_, result_.path);
    done_ = true;
    return result_;
  }

 private:
  cv::Size size_;
  cv::VideoWriter writer_;
  VideoResult result_;
  std::string tmp_;
  bool done_ = false;
};

// One run replayed frame by frame: its scene from the options' camera at the sample
// in force at each time, the path so far, and the HUD over it.
class RunPanel {
 public:
  RunPanel(OffscreenGl& gl, const RunPlayback& run, const VideoOptions& o, std::shared_ptr<Font> font)
      : run_(run), scene_(gl, run.track, run.magnetic_strip), w_(gl.width()), h_(gl.height()), view_(o.view),
        pitch_scale_(o.pitch_scale), top_(top_camera(run.track, w_, h_)), font_(std::move(font)) {
    if (run.poses.empty() || run.sensor_mm.size() != run.poses.size() || run.t_s.size() != run.poses.size()) {
      throw std::runtime_error("the run has no pose to render");
    }
  }
  double end_s() const { return run_.t_s.back(); }

  cv::Mat frame_at(double now) {
    while (row_ + 1 < run_.poses.size() && run_.t_s[row_ + 1] <= now) {
      ++row_;
      if (row_ % 4 == 0) trail_.push_back(run_.sensor_mm[row_]);
      // The error so far, for the inset: a gap where the sample is off the line.
      const double e = row_ < run_.error_mm.size() ? run_.error_mm[row_] : NAN;
      const double s = row_ < run_.s_mm.size() ? run_.s_mm[row_] : NAN;
      inset_s_.push_back(s);
      inset_e_.push_back(e);
      if (std::isfinite(e)) inset_max_ = std::max(inset_max_, std::abs(e));
    }
    RobotPose pose = run_.poses[row_];
    pose.pitch_rad *= pitch_scale_;
    const Camera cam = view_ == VideoView::chase    ? chase_camera(pose, w_, h_)
                       : view_ == VideoView::follow ? top_camera_at({pose.x_mm, pose.y_mm}, 900.0, w_, h_)
                                                    : top_;
    cv::Mat frame = scene_.render(cam, pose, run_.look, trail_);
    draw_hud(frame, now);
    return frame;
  }

 private:
  // The HUD, drawn with the same raster canvas as the figures.
  void draw_hud(cv::Mat& frame, double now) const {
    RasterCanvas raster(frame, font_);
    Canvas& hud = raster;
    const double px = static_cast<double>(h_) / 24.0 * std::min(1.0, 1.6 * w_ / h_ / (16.0 / 9.0));
    const double s = row_ < run_.s_mm.size() ? run_.s_mm[row_] : 0.0;
    const double w = static_cast<double>(w_), h = static_cast<double>(h_);
    hud.rect({0, 0, w, px * 3.2}, {255, 255, 255}, 0.75);
    const double err = row_ < run_.error_mm.size() ? run_.error_mm[row_] : 0.0;
    hud.text({px * 0.5, px * 1.25}, run_.name, px, palette::black, Align::left, false, true);
    hud.text({px * 0.5, px * 2.65},
             format("t = %.2f s", now) + (std::isfinite(err) ? format("   error %+.1f mm", err) : std::string("   off the line")), px,
             palette::black, Align::left);
    hud.text({w - px * 0.5, px * 2.65}, format("%.0f", s) + format(" / %.0f mm", run_.track.length_mm), px, palette::black,
             Align::right);
    const double frac = std::clamp(s / run_.track.length_mm, 0.0, 1.0);
    hud.rect({0, h - px * 0.5, w * frac, px * 0.5}, palette::blue);
    if (pitch_scale_ != 1.0) {
      hud.text({w - px * 0.5, h - px * 0.9}, format("pitch drawn x%g", pitch_scale_), px * 0.9, palette::black, Align::right);
    }
    draw_line_state(hud, px);
    if (!run_.error_mm.empty()) draw_error_inset(hud, px);
  }

  // What the firmware believes, at the band's top right: a coloured dot and its words.
  void draw_line_state(Canvas& hud, double px) const {
    const auto at = [&](const std::vector<double>& v) { return row_ < v.size() ? v[row_] : NAN; };
    const double lost = at(run_.line_lost), state = at(run_.line_state);
    if (!std::isfinite(lost) && !std::isfinite(state)) return;
    std::string words;
    Rgb color = palette::green;
    if (lost > 0.5) {
      words = "LINE LOST", color = palette::red;
    } else if (std::isfinite(state) && run_.magnetic_strip) {
      words = state > 0.5 ? "strip seen" : "no strip";
      if (state <= 0.5) color = palette::orange;
    } else if (std::isfinite(state)) {
      words = state > 0.5 ? "IR: line left" : state < -0.5 ? "IR: line right" : "IR: on the line";
      if (std::abs(state) > 0.5) color = palette::orange;
    } else {
      words = "line followed";
    }
    const double x = static_cast<double>(w_) - px * 0.5, y = px * 1.25, r = px * 0.35;
    hud.text({x, y}, words, px * 0.9, color, Align::right, false, true);
    const double dot_x = x - hud.text_width(words, px * 0.9, true) - px * 0.6;
    std::vector<cv::Point2d> dot;
    for (int i = 0; i < 20; ++i) dot.emplace_back(dot_x + r * std::cos(i * 0.314), y - px * 0.3 + r * std::sin(i * 0.314));
    hud.fill_polygon(dot, color);
  }

  // The lateral error against distance so far, under the HUD's band at the left (the robot
  // is at the bottom of a chase view, the track ahead in the middle): the track's light
  // zones and curves shaded as in Fig. 10, the axis growing with the largest error seen up
  // to Fig. 10's 30 mm (a lost run's wandering is clipped at the edge).
  void draw_error_inset(Canvas& hud, double px) const {
    const double w = static_cast<double>(w_), h = static_cast<double>(h_);
    const cv::Rect2d box{px * 0.4, px * 3.6, std::min(w * 0.48, px * 19), h * 0.24};
    hud.rect(box, {255, 255, 255}, 0.78);
    PlotStyle st;
    st.font_px = px * 0.62, st.small_px = px * 0.55, st.line_px = std::max(1.2, px * 0.07), st.axis_px = 1.0;
    Plot p(hud, {box.x + px * 2.1, box.y + px * 0.5, box.width - px * 2.5, box.height - px * 1.7}, st);
    const double lim = std::clamp(std::ceil(inset_max_ * 1.2 / 5.0) * 5.0, 5.0, 30.0);
    p.set_limits(0, run_.track.length_mm, -lim, lim);
    for (const TrackRegion& r : run_.track.regions) {
      if (r.kind == RegionKind::light_zone) p.shade_x(r.s_start_mm, r.s_end_mm, {255, 214, 60}, 0.4);
      if (r.kind == RegionKind::curve) p.shade_x(r.s_start_mm, r.s_end_mm, palette::blue, 0.12);
    }
    p.set_y_ticks({-lim, 0.0, lim}, {format("%.0f", -lim), "0", format("%.0f", lim)});
    p.axes("distance (mm)", "");
    p.line(inset_s_, inset_e_, palette::red);
    p.finish();
  }

  const RunPlayback& run_;
  SceneRenderer scene_;
  int w_, h_;
  VideoView view_;
  double pitch_scale_;
  Camera top_;
  std::shared_ptr<Font> font_;
  std::vector<Vec2> trail_;
  std::vector<double> inset_s_, inset_e_;
  double inset_max_ = 0.0;
  std::size_t row_ = 0;
};

int frame_count(double end_s, const VideoOptions& o) {
  const double end_t = o.max_seconds > 0 ? std::min(end_s, o.max_seconds) : end_s;
  return std::max(1, static_cast<int>(std::floor(end_t * o.fps)) + 1);
}

// A banner across a frozen panel: its text on a red band at mid-height.
void draw_banner(cv::Mat& frame, const std::string& text, const std::shared_ptr<Font>& font) {
  RasterCanvas raster(frame, font);
  Canvas& c = raster;
  const double w = frame.cols, h = frame.rows, px = h / 16.0;
  c.rect({0, h / 2 - px * 1.1, w, px * 1.9}, palette::red, 0.85);
  c.text({w / 2, h / 2 + px * 0.35}, text, px, {255, 255, 255}, Align::center, false, true);
}

}  // namespace

std::function<void(int, int)> video_progress_every_tenth(const std::function<void(const std::string&)>& log,
                                                         const std::string& what) {
  return [log, what](int done, int total) {
    if (log && (done == total || done % std::max(1, total / 10) == 0)) log(format("%s: %d/%d frames", what.c_str(), done, total));
  };
}

bool parse_video_view(const std::string& word, VideoView& view) {
  if (word == "chase") return view = VideoView::chase, true;
  if (word == "follow") return view = VideoView::follow, true;
  if (word == "overview" || word == "top") return view = VideoView::overview, true;
  return false;
}

VideoResult write_run_video(OffscreenGl& gl, const RunPlayback& r, const std::string& path, const VideoOptions& o,
                            const std::function<void(int, int)>& progress) {
  if (gl.width() != o.width || gl.height() != o.height) throw std::runtime_error("video size differs from the GL context");
  // Checked before the file is opened: a refused run leaves nothing behind.
  RunPanel panel(gl, r, o, Font::load_default());
  VideoFile file(path, o.fps, {o.width, o.height});
  const int frames = frame_count(panel.end_s(), o);
  for (int f = 0; f < frames; ++f) {
    file.write(panel.frame_at(f / o.fps));
    if (progress) progress(f + 1, frames);
  }
  return file.finish();
}

VideoResult write_comparison_video(OffscreenGl& gl, const std::vector<ComparisonPanel>& panels, const std::string& path,
                                   const VideoOptions& o, const std::function<void(int, int)>& progress) {
  const int n = static_cast<int>(panels.size());
  if (n == 0) throw std::runtime_error(path + ": no run to compare");
  if (gl.width() * n != o.width || gl.height() != o.height) throw std::runtime_error("the GL context is not one panel's size");
  auto font = Font::load_default();
  std::vector<std::unique_ptr<RunPanel>> players;
  double end_s = 0.0;
  for (const ComparisonPanel& p : panels) {
    if (!p.run) throw std::runtime_error(path + ": a panel without a run");
    players.push_back(std::make_unique<RunPanel>(gl, *p.run, o, font));
    end_s = std::max(end_s, players.back()->end_s());
  }
  VideoFile file(path, o.fps, {o.width, o.height});
  const int frames = frame_count(end_s, o);
  std::vector<cv::Mat> frozen(panels.size());  // each ended run's last frame, bannered
  std::vector<cv::Mat> row(panels.size());
  for (int f = 0; f < frames; ++f) {
    const double now = f / o.fps;
    for (std::size_t k = 0; k < panels.size(); ++k) {
      if (!frozen[k].empty()) {
        row[k] = frozen[k];
        continue;
      }
      row[k] = players[k]->frame_at(now);
      if (now >= players[k]->end_s()) {
        frozen[k] = row[k].clone();
        if (!panels[k].end_banner.empty()) draw_banner(frozen[k], panels[k].end_banner, font);
        row[k] = frozen[k];
      }
    }
    cv::Mat frame;
    cv::hconcat(row, frame);
    file.write(frame);
    if (progress) progress(f + 1, frames);
  }
  return file.finish();
}

}  // namespace magnav::render
