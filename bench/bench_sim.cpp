// One paper run: simulate (plant, sensors, firmware, scheduler) and, separately, what
// writing its telemetry costs. Reports the real-time factor (simulated s per wall s) and
// vs_target, the 5 ms per run over the measured time (>= 1: met).
#include <benchmark/benchmark.h>

#include "bench/bench_target.hpp"

#include <filesystem>

#include "core/huge_pages.hpp"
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
int main(int argc, char** argv) {
  magnav::keep_freed_memory_for_reuse();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
