// Off-screen rendering speed at 1280x720 (llvmpipe through OSMesa or EGL): frames per
// second for the chase and top views, with a path overlay of a few hundred points; and
// video encoding alone (frames per second into the codec `magnav video` picks first).
// vs_target is the measured rate over the target (>= 1: met).
#include <benchmark/benchmark.h>

#include "bench/bench_target.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/videoio.hpp>

#include "core/track_file.hpp"
#include "render/scene.hpp"

namespace {

using namespace magnav;

void render_frames(benchmark::State& state, bool chase, int samples) {
  const Track t = load_track_file(MAGNAV_SOURCE_DIR "/scenarios/tracks/paper.json");
  auto gl = render::OffscreenGl::create(1280, 720, samples);
  render::SceneRenderer scene(*gl, t, true);
  std::vector<Vec2> path;
  for (double s = 0; s < 1500; s += 4) path.push_back(track_pose_at(t, s).position);
  render::RobotPose pose{300, 0, 0, 0.02, 0, 0};
  const render::Camera top = render::top_camera(t, 1280, 720);
  bench::TargetClock clock(1.0 / 100.0);
  clock.start();
  for (auto _ : state) {
    pose.wheel_left_rad += 0.1;
    cv::Mat img = scene.render(chase ? render::chase_camera(pose, 1280, 720) : top, pose, {}, path);
    benchmark::DoNotOptimize(img.data);
  }
  state.counters["fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  clock.stop_and_report(state);
  state.SetLabel(gl->provider());
}

// Encoding only: one rendered frame, its pixels nudged each time so the codec cannot
// skip it, written through the first codec that opens (as magnav video does).
void BM_EncodeVideo1280x720(benchmark::State& state) {
  const Track t = load_track_file(MAGNAV_SOURCE_DIR "/scenarios/tracks/paper.json");
  auto gl = render::OffscreenGl::create(1280, 720);
  render::SceneRenderer scene(*gl, t, true);
  render::RobotPose pose{300, 0, 0, 0.02, 0, 0};
  const cv::Mat frame = scene.render(render::chase_camera(pose, 1280, 720), pose, {}, {}).clone();
  const std::string path = (std::filesystem::temp_directory_path() / "magnav-bench-encode.mp4").string();
  cv::VideoWriter writer;
  const char* used = "";
  for (const char* fourcc : {"avc1", "mp4v", "MJPG"}) {
    if (writer.open(path, cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), 25.0, frame.size())) {
      used = fourcc;
      break;
    }
  }
  if (!writer.isOpened()) {
    state.SkipWithError("no video codec opens");
    return;
  }
  cv::Mat f = frame.clone();
  int k = 0;
  for (auto _ : state) {
    f.row(k % f.rows).setTo(cv::Scalar(k % 255, 0, 0));  // every frame differs from the last
    ++k;
    writer.write(f);
  }
  writer.release();
  std::filesystem::remove(path);
  state.counters["fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(used);
}

// 4x MSAA, as the figures and videos render by default; and without anti-aliasing
// (llvmpipe's multisampled draw and resolve cost ~3x the plain frame).
void BM_RenderChase1280x720(benchmark::State& s) { render_frames(s, true, 4); }
void BM_RenderTop1280x720(benchmark::State& s) { render_frames(s, false, 4); }
void BM_RenderChase1280x720NoMsaa(benchmark::State& s) { render_frames(s, true, 1); }
void BM_RenderChase1280x720Msaa2(benchmark::State& s) { render_frames(s, true, 2); }
BENCHMARK(BM_RenderChase1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderChase1280x720Msaa2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderTop1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderChase1280x720NoMsaa)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EncodeVideo1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
