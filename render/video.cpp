#include "render/video.hpp"
#include "core/format.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "render/plot.hpp"
#include "render/run_frames.hpp"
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
    const Codec codecs[] = {
        {"avc1", "H.264 (avc1)", ".mp4"}, {"mp4v", "MPEG-4 (mp4v)", ".mp4"}, {"MJPG", "Motion-JPEG (MJPG)", ".avi"}};
    for (const Codec& c : codecs) {
      std::filesystem::path out = target;
      out.replace_extension(c.extension);
      tmp_ = out.string() + ".part" + c.extension;  // the container follows the extension
      writer_.open(tmp_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(c.fourcc[0], c.fourcc[1], c.fourcc[2], c.fourcc[3]),
                   fps, size);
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
      if (m.cols != size_.width || m.rows != size_.height)
        throw std::runtime_error(tmp_ + ": a frame reads back at the wrong size");
    }
    if (counted != result_.frames) {
      throw std::runtime_error(tmp_ + ": wrote " + std::to_string(result_.frames) + " frames, read back " +
                               std::to_string(counted));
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
    if (log && (done == total || done % std::max(1, total / 10) == 0))
      log(format("%s: %d/%d frames", what.c_str(), done, total));
  };
}

std::string video_summary(const VideoResult& written, const VideoOptions& options) {
  return format("%s: %d frames of %dx%d at %.0f fps, %s", written.path.c_str(), written.frames, options.width,
                options.height, options.fps, written.codec.c_str());
}

bool parse_video_view(const std::string& word, VideoView& view) {
  if (word == "chase") return view = VideoView::chase, true;
  if (word == "follow") return view = VideoView::follow, true;
  if (word == "overview" || word == "top") return view = VideoView::overview, true;
  return false;
}

VideoResult write_run_video(OffscreenGl& gl, const RunPlayback& r, const std::string& path, const VideoOptions& o,
                            const std::function<void(int, int)>& progress) {
  if (gl.width() != o.width || gl.height() != o.height)
    throw std::runtime_error("video size differs from the GL context");
  // Checked before the file is opened: a refused run leaves nothing behind.
  RunScene scene(gl, r, o);
  RunHud hud(r, o.width, o.height, o.pitch_scale, Font::load_default());
  VideoFile file(path, o.fps, {o.width, o.height});
  const int frames = frame_count(scene.end_s(), o);
  for (int f = 0; f < frames; ++f) {
    const double now = f / o.fps;
    hud.catch_up(scene.advance_to(now));
    cv::Mat frame = scene.render();
    hud.draw(frame, now);
    file.write(frame);
    if (progress) progress(f + 1, frames);
  }
  return file.finish();
}

namespace {

// The frames of a comparison: each panel's picture at each time, held (under its banner)
// once its run has ended; `picture(k, now)` gives panel k's frame, HUD drawn.
template <class Picture>
VideoResult write_panels(VideoFile& file, const std::vector<ComparisonPanel>& panels, const std::vector<double>& end_s,
                         const VideoOptions& o, const std::shared_ptr<Font>& font, Picture picture,
                         const std::function<void(int, int)>& progress) {
  const int frames = frame_count(*std::max_element(end_s.begin(), end_s.end()), o);
  std::vector<cv::Mat> frozen(panels.size());  // each ended run's last frame, bannered
  std::vector<cv::Mat> row(panels.size());
  for (int f = 0; f < frames; ++f) {
    const double now = f / o.fps;
    for (std::size_t k = 0; k < panels.size(); ++k) {
      if (!frozen[k].empty()) {
        row[k] = frozen[k];
        continue;
      }
      row[k] = picture(k, f, now);
      if (now >= end_s[k]) {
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

void check_panels(const std::vector<ComparisonPanel>& panels, const std::string& path) {
  if (panels.empty()) throw std::runtime_error(path + ": no run to compare");
  for (const ComparisonPanel& p : panels)
    if (!p.run) throw std::runtime_error(path + ": a panel without a run");
}

}  // namespace

VideoResult write_comparison_video(OffscreenGl& gl, const std::vector<ComparisonPanel>& panels, const std::string& path,
                                   const VideoOptions& o, const std::function<void(int, int)>& progress) {
  check_panels(panels, path);
  const int n = static_cast<int>(panels.size());
  if (gl.width() * n != o.width || gl.height() != o.height)
    throw std::runtime_error("the GL context is not one panel's size");
  auto font = Font::load_default();
  std::vector<std::unique_ptr<RunScene>> scenes;
  std::vector<std::unique_ptr<RunHud>> huds;
  std::vector<double> end_s;
  for (const ComparisonPanel& p : panels) {
    scenes.push_back(std::make_unique<RunScene>(gl, *p.run, o));
    huds.push_back(std::make_unique<RunHud>(*p.run, gl.width(), gl.height(), o.pitch_scale, font));
    end_s.push_back(scenes.back()->end_s());
  }
  VideoFile file(path, o.fps, {o.width, o.height});
  return write_panels(
      file, panels, end_s, o, font,
      [&](std::size_t k, int, double now) {
        huds[k]->catch_up(scenes[k]->advance_to(now));
        cv::Mat panel = scenes[k]->render();
        huds[k]->draw(panel, now);
        return panel;
      },
      progress);
}

VideoSetResult write_run_videos_and_comparison(OffscreenGl& gl, const std::vector<ComparisonPanel>& panels,
                                               const std::vector<std::string>& run_paths,
                                               const std::string& comparison_path, const VideoOptions& o,
                                               const std::function<void(int, int)>& progress) {
  check_panels(panels, comparison_path);
  const int n = static_cast<int>(panels.size());
  if (gl.width() != o.width || gl.height() != o.height)
    throw std::runtime_error("video size differs from the GL context");
  if (run_paths.size() != panels.size()) throw std::runtime_error(comparison_path + ": one run video path per panel");
  if (o.view != VideoView::chase)
    throw std::runtime_error(comparison_path + ": panels cut from the run frames need the chase view");
  if (o.width % n != 0) throw std::runtime_error(comparison_path + ": the width does not split into equal panels");
  const int panel_w = o.width / n;
  auto font = Font::load_default();
  std::vector<std::unique_ptr<RunScene>> scenes;
  std::vector<std::unique_ptr<RunHud>> run_huds, panel_huds;
  std::vector<std::unique_ptr<VideoFile>> run_files;
  std::vector<double> end_s;
  std::vector<int> run_frames;
  for (const ComparisonPanel& p : panels) {
    scenes.push_back(std::make_unique<RunScene>(gl, *p.run, o));
    run_huds.push_back(std::make_unique<RunHud>(*p.run, o.width, o.height, o.pitch_scale, font));
    panel_huds.push_back(std::make_unique<RunHud>(*p.run, panel_w, o.height, o.pitch_scale, font));
    end_s.push_back(scenes.back()->end_s());
    run_frames.push_back(frame_count(end_s.back(), o));
  }
  for (const std::string& path : run_paths)
    run_files.push_back(std::make_unique<VideoFile>(path, o.fps, cv::Size(o.width, o.height)));
  VideoFile file(comparison_path, o.fps, {o.width, o.height});
  // A chase camera's picture for a panel is the centre of the run's: the same vertical
  // field of view, half the width.
  const cv::Rect centre((o.width - panel_w) / 2, 0, panel_w, o.height);
  VideoSetResult out;
  out.comparison = write_panels(
      file, panels, end_s, o, font,
      [&](std::size_t k, int f, double now) {
        const std::size_t row = scenes[k]->advance_to(now);
        run_huds[k]->catch_up(row);
        panel_huds[k]->catch_up(row);
        const cv::Mat picture = scenes[k]->render();
        if (f < run_frames[k]) {
          cv::Mat frame = picture.clone();
          run_huds[k]->draw(frame, now);
          run_files[k]->write(frame);
        }
        cv::Mat panel = picture(centre).clone();
        panel_huds[k]->draw(panel, now);
        return panel;
      },
      progress);
  for (auto& f : run_files) out.runs.push_back(f->finish());
  return out;
}

}  // namespace magnav::render
