// The speed targets as ratios: a benchmark times its own loop and reports
// vs_target = target time per iteration / measured time per iteration (>= 1: met).
#pragma once

#include <chrono>

#include <benchmark/benchmark.h>

namespace magnav::bench {

class TargetClock {
 public:
  explicit TargetClock(double target_s_per_iteration) : target_(target_s_per_iteration) {}
  void start() { t0_ = std::chrono::steady_clock::now(); }
  void stop_and_report(benchmark::State& state) const {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double per = s / static_cast<double>(state.iterations());
    state.counters["vs_target"] = benchmark::Counter(per > 0 ? target_ / per : 0.0);
  }

 private:
  double target_;
  std::chrono::steady_clock::time_point t0_;
};

// Google Benchmark's own main, for a program whose main first handles options of its own.
inline int run_registered_benchmarks(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace magnav::bench
