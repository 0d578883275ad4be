// One paper run: simulate (plant, sensors, firmware, scheduler) and, separately, what
// writing its telemetry costs. Reports the real-time factor (simulated s per wall s) and
// vs_target, the goal of 5 ms per run (bench/README.md) over the measured time (>= 1: met).
#include <benchmark/benchmark.h>

#include "bench/bench_target.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "core/memory_policy.hpp"
#include "core/telemetry.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace magnav;

const sim::Scenario& scenario(const char* name) {
  static sim::Scenario mag = sim::load_scenario_file(MAGNAV_SOURCE_DIR "/scenarios/paper-magnetic.json");
  static sim::Scenario ir = sim::load_scenario_file(MAGNAV_SOURCE_DIR "/scenarios/paper-ir.json");
  return std::string(name) == "ir" ? ir : mag;
}

const std::string& csv_path() {
  static const std::string p = (std::filesystem::temp_directory_path() / "magnav-bench-telemetry.csv").string();
  return p;
}

void run_paper(benchmark::State& state, const char* which, bool csv) {
  const sim::Scenario& sc = scenario(which);
  double simulated = 0.0;
  bench::TargetClock clock(0.005);
  clock.start();
  for (auto _ : state) {
    sim::RunResult r = sim::run_scenario(sc);
    simulated = r.release_time_s + r.duration_s;
    if (csv) write_telemetry_csv(csv_path(), r.telemetry);
    benchmark::DoNotOptimize(r.telemetry.rows());
  }
  state.counters["sim_s"] = simulated;
  state.counters["realtime_x"] = benchmark::Counter(simulated, benchmark::Counter::kIsIterationInvariantRate);
  clock.stop_and_report(state);
}

void BM_PaperMagneticRun(benchmark::State& s) { run_paper(s, "magnetic", false); }
void BM_PaperMagneticRunWritingCsv(benchmark::State& s) { run_paper(s, "magnetic", true); }
void BM_PaperIrRun(benchmark::State& s) { run_paper(s, "ir", false); }

BENCHMARK(BM_PaperMagneticRun)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperMagneticRunWritingCsv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperIrRun)->Unit(benchmark::kMillisecond);

}  // namespace

// Runs one after another in one process, as magnav's commands run them: with the same
// allocator setting (cli_main.cpp), so that a run reuses the memory the last one freed
// instead of faulting in fresh pages (which would time glibc's heap trimming, not the
// simulation).
// `--paper-run-ms N` prints the median milliseconds of N magnetic paper runs in this
// process (after one not counted), for scripts/bench.sh's in-process pairing with MuJoCo's
// stepping (bench/mujoco_twip_plant.cpp times its own loop the same way).
int main(int argc, char** argv) {
  magnav::keep_freed_memory_for_reuse();
  if (argc == 3 && std::string(argv[1]) == "--paper-run-ms") {
    const int n = std::atoi(argv[2]);
    if (n < 1) {
      std::fprintf(stderr, "magnav_bench_sim: --paper-run-ms wants a count of runs >= 1, got '%s'\n", argv[2]);
      return 2;
    }
    const magnav::sim::Scenario& sc = scenario("magnetic");
    benchmark::DoNotOptimize(magnav::sim::run_scenario(sc).telemetry.rows());
    std::vector<double> ms;
    for (int k = 0; k < n; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const magnav::sim::RunResult r = magnav::sim::run_scenario(sc);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      benchmark::DoNotOptimize(r.telemetry.rows());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("%.3f\n", n % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]));
    return 0;
  }
  return magnav::bench::run_registered_benchmarks(argc, argv);
}
