#include "core/format.hpp"
#include "render/video.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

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

}  // namespace

VideoResult write_run_video(OffscreenGl& gl, const RunPlayback& r, const std::string& path, const VideoOptions& o,
                            const std::function<void(int, int)>& progress) {
  if (gl.width() != o.width || gl.height() != o.height) throw std::runtime_error("video size differs from the GL context");
  const auto& poses = r.poses;
  const auto& t = r.t_s;
  // Checked before the file is opened: a refused run leaves nothing behind.
  if (poses.empty() || r.sensor_mm.size() != poses.size() || t.size() != poses.size()) {
    throw std::runtime_error("the run has no pose to render");
  }
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  const Codec codecs[] = {{"avc1", "H.264 (avc1)", ".mp4"}, {"mp4v", "MPEG-4 (mp4v)", ".mp4"}, {"MJPG", "Motion-JPEG (MJPG)", ".avi"}};
  cv::VideoWriter writer;
  VideoResult result;
  std::string tmp;
  for (const Codec& c : codecs) {
    std::filesystem::path out = target;
    out.replace_extension(c.extension);
    tmp = out.string() + ".part" + c.extension;  // the container follows the extension
    writer.open(tmp, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(c.fourcc[0], c.fourcc[1], c.fourcc[2], c.fourcc[3]), o.fps,
                {o.width, o.height});
    if (writer.isOpened()) {
      result.path = out.string();
      result.codec = c.name;
      break;
    }
    std::filesystem::remove(tmp);
  }
  if (!writer.isOpened()) throw std::runtime_error(path + ": no video codec available (H.264, MPEG-4 or MJPG through FFmpeg)");

  SceneRenderer scene(gl, r.track, r.magnetic_strip);
  const double end_t = o.max_seconds > 0 ? std::min(t.back(), o.max_seconds) : t.back();
  const int frames = std::max(1, static_cast<int>(std::floor(end_t * o.fps)) + 1);
  const Camera top = top_camera(r.track, o.width, o.height);
  auto font = Font::load_default();
  std::vector<Vec2> trail;
  std::size_t row = 0;
  for (int f = 0; f < frames; ++f) {
    const double now = f / o.fps;
    while (row + 1 < poses.size() && t[row + 1] <= now) {
      ++row;
      if (row % 4 == 0) trail.push_back(r.sensor_mm[row]);
    }
    const RobotPose& pose = poses[row];
    cv::Mat frame = scene.render(o.chase ? chase_camera(pose, o.width, o.height) : top, pose, r.look, trail);
    // The HUD, drawn with the same raster canvas as the figures.
    RasterCanvas raster(frame, font);
    Canvas& hud = raster;
    const double px = static_cast<double>(o.height) / 24.0;
    const double s = row < r.s_mm.size() ? r.s_mm[row] : 0.0;
    const double w = static_cast<double>(o.width), h = static_cast<double>(o.height);
    hud.rect({0, 0, w, px * 1.8}, {255, 255, 255}, 0.75);
    const double err = row < r.error_mm.size() ? r.error_mm[row] : 0.0;
    hud.text({px * 0.5, px * 1.25},
             r.name + format("   t = %.2f s", now) + (std::isfinite(err) ? format("   error %+.1f mm", err) : std::string("   off the line")),
             px, palette::black, Align::left);
    const double frac = std::clamp(s / r.track.length_mm, 0.0, 1.0);
    hud.rect({0, h - px * 0.5, w * frac, px * 0.5}, palette::blue);
    hud.text({w - px * 0.5, px * 1.25}, format("%.0f", s) + format(" / %.0f mm", r.track.length_mm), px, palette::black, Align::right);
    const cv::Mat& out = raster.mat();
    if (out.cols != o.width || out.rows != o.height || out.type() != CV_8UC3) throw std::runtime_error("frame of the wrong size");
    writer.write(out);
    result.frames++;
    if (progress) progress(f + 1, frames);
  }
  writer.release();
  cv::VideoCapture check(tmp, cv::CAP_FFMPEG);
  int counted = 0;
  for (cv::Mat m; check.read(m); ++counted) {
    if (m.cols != o.width || m.rows != o.height) throw std::runtime_error(tmp + ": a frame reads back at the wrong size");
  }
  if (counted != result.frames) {
    throw std::runtime_error(tmp + ": wrote " + std::to_string(result.frames) + " frames, read back " + std::to_string(counted));
  }
  std::filesystem::rename(tmp, result.path);
  return result;
}

}  // namespace magnav::render
