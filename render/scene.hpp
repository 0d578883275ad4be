// The 3-D scene of a run: floor, the line (black tape or magnetic strip), light pools,
// the robot posed from telemetry, and the path so far. Lengths in millimetres, world z up;
// the floor is z = 0.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/telemetry.hpp"
#include "core/track.hpp"
#include "render/offscreen_gl.hpp"
#include "render/robot_shape.hpp"

namespace magnav::render {

struct RobotPose {
  double x_mm = 0, y_mm = 0, heading_rad = 0, pitch_rad = 0;
  double wheel_left_rad = 0, wheel_right_rad = 0;
};

struct Camera {
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();
  // Pixel (column, row from the top) of a world point, for an image of w x h.
  cv::Point2f project(const Eigen::Vector3f& world_mm, int w, int h) const;
};

// Orthographic, straight down, framing the track (and its light zones) with a margin.
Camera top_camera(const Track& track, int w, int h, double margin_mm = 120);
// Orthographic, straight down, centred on a floor point, `span_mm` across the image width.
Camera top_camera_at(Vec2 centre, double span_mm, int w, int h);
// Robot poses from telemetry rows: the axle pose, pitch (pitch_true_deg, else pitch_deg,
// else upright) and wheel angles integrated from the step rates at `steps_per_rev`
// (microsteps per wheel revolution). Empty when the log has no axle pose.
std::vector<RobotPose> poses_from_telemetry(const TelemetryTable& t, double steps_per_rev);
// How far a wheel turns (rad) at a STEP rate held for dt, steps_per_rev microsteps a turn:
// the wheels' angles in every view that draws them from a log's step rates.
inline double wheel_turn_rad(double step_rate_sps, double dt_s, double steps_per_rev) {
  return step_rate_sps * dt_s * 2 * kPi / steps_per_rev;
}
// The axle's frame (turned by the heading) and the chassis's (also pitched) in the world:
// the robot model's body coordinates map to the floor's through the chassis frame.
Eigen::Affine3f axle_to_world(const RobotPose& pose, const RobotLook& look);
Eigen::Affine3f chassis_to_world(const RobotPose& pose, const RobotLook& look);
// Perspective from `eye_mm` toward `target_mm`, z up, `fov_deg` the vertical field of view.
Camera perspective_camera(const Eigen::Vector3f& eye_mm, const Eigen::Vector3f& target_mm, double fov_deg, int w,
                          int h);
// Perspective, behind and above the robot, looking where it goes.
Camera chase_camera(const RobotPose& pose, int w, int h);

struct Colors {
  static constexpr std::array<float, 3> floor{0.80f, 0.78f, 0.74f};
  static constexpr std::array<float, 3> tape{0.05f, 0.05f, 0.06f};
  static constexpr std::array<float, 3> strip{0.55f, 0.20f, 0.18f};
  static constexpr std::array<float, 3> wheel{0.12f, 0.12f, 0.12f};
  static constexpr std::array<float, 3> sensor{0.95f, 0.70f, 0.10f};
  static constexpr std::array<float, 3> path{0.85f, 0.10f, 0.10f};
};

class SceneRenderer {
 public:
  // The strip is drawn for magnetic runs, black tape otherwise.
  SceneRenderer(OffscreenGl& gl, const Track& track, bool magnetic_strip);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // One frame: the scene, the robot at `pose`, `path` (floor points) as an overlay.
  cv::Mat render(const Camera& camera, const RobotPose& pose, const RobotLook& look, const std::vector<Vec2>& path);

 private:
  struct Mesh {
    unsigned vao = 0, vbo = 0;
    int count = 0;
    unsigned mode = 0;
  };
  Mesh upload(const std::vector<float>& vertices, unsigned mode);
  void draw(const Mesh& m, const Eigen::Matrix4f& model, const Camera& cam, float unlit);
  void release_robot();

  OffscreenGl& gl_;
  unsigned program_ = 0;
  int u_mvp_ = -1, u_model_ = -1, u_unlit_ = -1, u_shadow_ = -1, u_glossy_ = -1, u_light_ = -1, u_eye_ = -1;
  bool shadow_pass_ = false, glossy_ = false;
  Mesh world_, light_;
  Mesh robot_body_, robot_wheels_[2];
  RobotLook robot_look_;
  bool robot_ = false;
};

}  // namespace magnav::render
