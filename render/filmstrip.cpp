#include "render/filmstrip.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/format.hpp"
#include "render/scene.hpp"

namespace magnav::render {

std::vector<std::pair<cv::Mat, std::string>> render_filmstrip(OffscreenGl& gl, const RunPlayback& r,
                                                              const std::vector<double>& s_mm, int frame_px) {
  std::vector<std::pair<cv::Mat, std::string>> out;
  SceneRenderer scene(gl, r.floor.pieces.empty() ? r.track : r.floor, r.magnetic_strip);
  for (double target : s_mm) {
    std::size_t best = 0;
    double err = 1e18;
    for (std::size_t i = 0; i < r.s_mm.size() && i < r.poses.size(); ++i) {
      if (std::abs(r.s_mm[i] - target) < err) err = std::abs(r.s_mm[i] - target), best = i;
    }
    if (r.poses.empty()) break;
    best = std::min(best, r.poses.size() - 1);
    std::vector<Vec2> path;
    for (std::size_t i = 0; i <= best; i += 4) path.push_back(r.sensor_mm[i]);
    const RobotPose& pose = r.poses[best];
    cv::Mat img = scene.render(top_camera_at({pose.x_mm, pose.y_mm}, 700, gl.width(), gl.height()), pose, r.look, path);
    cv::Mat small;
    cv::resize(img, small, {frame_px, frame_px * gl.height() / gl.width()}, 0, 0, cv::INTER_AREA);
    out.emplace_back(
        small, format("t = %.1f s", r.t_s[best]) + format(", s = %.0f mm", r.s_mm[std::min(best, r.s_mm.size() - 1)]));
  }
  return out;
}

}  // namespace magnav::render
