// Off-screen rendering speed at 1280x720 (llvmpipe through OSMesa or EGL): frames per
// second for the chase and top views, with a path overlay of a few hundred points.
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/track_json.hpp"
#include "render/scene.hpp"

namespace {

using namespace magnav;

void render_frames(benchmark::State& state, bool chase) {
  const Track t = load_track_file(MAGNAV_SOURCE_DIR "/scenarios/tracks/paper.json");
  auto gl = render::OffscreenGl::create(1280, 720);
  render::SceneRenderer scene(*gl, t, true);
  std::vector<Vec2> path;
  for (double s = 0; s < 1500; s += 4) path.push_back(track_pose_at(t, s).position);
  render::RobotPose pose{300, 0, 0, 0.02, 0, 0};
  const render::Camera top = render::top_camera(t, 1280, 720);
  for (auto _ : state) {
    pose.wheel_left_rad += 0.1;
    cv::Mat img = scene.render(chase ? render::chase_camera(pose, 1280, 720) : top, pose, {}, path);
    benchmark::DoNotOptimize(img.data);
  }
  state.counters["fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(gl->provider());
}

void BM_RenderChase1280x720(benchmark::State& s) { render_frames(s, true); }
void BM_RenderTop1280x720(benchmark::State& s) { render_frames(s, false); }
BENCHMARK(BM_RenderChase1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderTop1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
