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

VideoResult write_run_video(OffscreenGl& gl, const RunData& r, const std::string& path, const VideoOptions& o,
                            const std::function<void(int, int)>& progress) {
  if (gl.width() != o.width || gl.height() != o.height) throw std::runtime_error("video size differs from the GL context");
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

  const bool magnetic = r.scenario.robot.firmware.modality == static_cast<int32_t>(fw::Modality::hall);
  SceneRenderer scene(gl, r.scenario.track, magnetic);
  const auto poses = poses_from_telemetry(r.run.telemetry);
  const auto& t = r.run.telemetry.columns[0];
  const auto* sx = r.run.telemetry.column("sx_mm");
  const auto* sy = r.run.telemetry.column("sy_mm");
  const auto* e_true = r.run.telemetry.column("e_true_mm");
  if (poses.empty() || !sx || !sy) throw std::runtime_error("the run has no pose to render");
  const double end_t = o.max_seconds > 0 ? std::min(t.back(), o.max_seconds) : t.back();
  const int frames = std::max(1, static_cast<int>(std::floor(end_t * o.fps)) + 1);
  RobotLook look;
  look.wheel_radius_mm = r.scenario.robot.plant.wheel_radius_m * 1000;
  look.track_width_mm = r.scenario.robot.plant.track_width_m * 1000;
  look.lookahead_mm = r.scenario.robot.geometry.lookahead_mm;
  look.magnetic = magnetic;
  const Camera top = top_camera(r.scenario.track, o.width, o.height);
  auto font = Font::load_default();
  std::vector<Vec2> trail;
  std::size_t row = 0;
  for (int f = 0; f < frames; ++f) {
    const double now = f / o.fps;
    while (row + 1 < poses.size() && t[row + 1] <= now) {
      ++row;
      if (row % 4 == 0) trail.push_back({(*sx)[row], (*sy)[row]});
    }
    const RobotPose& pose = poses[row];
    cv::Mat frame = scene.render(o.chase ? chase_camera(pose, o.width, o.height) : top, pose, look, trail);
    // The HUD, drawn with the same raster canvas as the figures.
    RasterCanvas raster(frame, font);
    Canvas& hud = raster;
    const double px = static_cast<double>(o.height) / 24.0;
    const double s = row < r.aligned.s_mm.size() ? r.aligned.s_mm[row] : 0.0;
    const double w = static_cast<double>(o.width), h = static_cast<double>(o.height);
    hud.rect({0, 0, w, px * 1.8}, {255, 255, 255}, 0.75);
    hud.text({px * 0.5, px * 1.25}, r.scenario.name + format("   t = %.2f s", now) + format("   error %+.1f mm", e_true ? (*e_true)[row] : 0.0),
             px, palette::black, Align::left);
    const double frac = std::clamp(s / r.scenario.track.length_mm, 0.0, 1.0);
    hud.rect({0, h - px * 0.5, w * frac, px * 0.5}, palette::blue);
    hud.text({w - px * 0.5, px * 1.25}, format("%.0f", s) + format(" / %.0f mm", r.scenario.track.length_mm), px, palette::black, Align::right);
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
