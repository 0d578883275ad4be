// Analysis throughput on a one-million-row log (the size of a long real-robot session):
// parsing alone, alignment alone, metrics alone (of a run aligned once, outside the loop),
// alignment + metrics, and the whole path from CSV text. vs_target is rows/s over the
// issue's 5 M rows/s (>= 1: met), for the last two.
#include <benchmark/benchmark.h>

#include "core/memory_policy.hpp"

#include "bench/bench_target.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "analysis/align.hpp"
#include "analysis/analyze.hpp"
#include "analysis/metrics.hpp"
#include "core/atomic_file.hpp"
#include "core/telemetry.hpp"
#include "core/track_file.hpp"

namespace {

using namespace magnav;

const Track& paper() {
  static const Track t = load_track_file(MAGNAV_SOURCE_DIR "/scenarios/tracks/paper.json");
  return t;
}

// A posed log at 200 Hz that laps the paper track with a wobble; the pose stays near the
// line so every sample aligns, as in a real run.
const std::string& million_row_csv() {
  static const std::string csv = [] {
    const Track& t = paper();
    TelemetryTable log;
    for (auto c : kTelemetryColumns) log.add_column(c);
    const std::size_t n = 1'000'000;
    for (auto& c : log.columns) c.reserve(n);
    // Slow enough that a million rows at 200 Hz cover the track once.
    const double dt = 0.005, v = t.length_mm / (n * dt);
    for (std::size_t i = 0; i < n; ++i) {
      double time = dt * static_cast<double>(i), s = v * time;
      double e = 2.0 * std::sin(time * 3.0);
      Pose2 p = track_pose_at(t, s);
      Vec2 q = p.position + e * left_normal(p.heading_rad);
      double row[] = {time,
                      s,
                      p.position.x_mm,
                      p.position.y_mm,
                      p.heading_rad,
                      q.x_mm,
                      q.y_mm,
                      0.4 * std::sin(time),
                      e + 0.1,
                      1,
                      e,
                      0.4 * std::sin(time),
                      500,
                      500,
                      500,
                      0,
                      0};
      static_assert(sizeof row / sizeof row[0] == kTelemetryColumnCount);
      for (std::size_t c = 0; c < log.columns.size(); ++c) log.columns[c].push_back(std::round(row[c] * 1e4) / 1e4);
    }
    return format_telemetry_csv(log);
  }();
  return csv;
}

void BM_ParseTelemetry(benchmark::State& state) {
  const std::string& csv = million_row_csv();
  std::size_t rows = 0;
  for (auto _ : state) {
    TelemetryTable t = parse_telemetry_csv(csv, "bench.csv", magnav::TelemetryReadOptions::contract_only());
    rows = t.rows();
    benchmark::DoNotOptimize(t.columns.data());
  }
  state.counters["rows/s"] =
      benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["fields/s"] = benchmark::Counter(static_cast<double>(rows * kTelemetryColumns.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
  state.SetBytesProcessed(static_cast<int64_t>(csv.size()) * state.iterations());
}

// The parsed log, once for the benchmarks that start from it.
const TelemetryTable& million_row_log() {
  static const TelemetryTable t = parse_telemetry_csv(million_row_csv(), "bench.csv");
  return t;
}

void BM_Align(benchmark::State& state) {
  const TelemetryTable& t = million_row_log();
  for (auto _ : state) {
    AlignedRun run = align_telemetry(t, paper(), AlignOptions{}, "bench.csv");
    benchmark::DoNotOptimize(run.s_mm.data());
  }
  state.counters["rows/s"] =
      benchmark::Counter(static_cast<double>(t.rows()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Metrics(benchmark::State& state) {
  const AlignedRun run = align_telemetry(million_row_log(), paper(), AlignOptions{}, "bench.csv");
  for (auto _ : state) {
    RunMetrics m = compute_run_metrics(run, paper(), MetricsOptions{});
    benchmark::DoNotOptimize(m.primary.overall.rmse_mm);
  }
  state.counters["rows/s"] =
      benchmark::Counter(static_cast<double>(run.s_mm.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_AlignAndMetrics(benchmark::State& state) {
  const TelemetryTable& t = million_row_log();
  bench::TargetClock clock(static_cast<double>(t.rows()) / 5e6);
  clock.start();
  for (auto _ : state) {
    RunMetrics m = analyze_run(AnalysisInput::of_table(t, "bench.csv"), paper(), {}).metrics;
    benchmark::DoNotOptimize(m.primary.overall.rmse_mm);
  }
  state.counters["rows/s"] =
      benchmark::Counter(static_cast<double>(t.rows()), benchmark::Counter::kIsIterationInvariantRate);
  clock.stop_and_report(state);
}

void BM_AnalyzeFromCsvText(benchmark::State& state) {
  const std::string& csv = million_row_csv();
  bench::TargetClock clock(1e6 / 5e6);
  clock.start();
  for (auto _ : state) {
    TelemetryTable t = parse_telemetry_csv(csv, "bench.csv", magnav::TelemetryReadOptions::contract_only());
    RunMetrics m = analyze_run(AnalysisInput::of_table(t, "bench.csv"), paper(), {}).metrics;
    benchmark::DoNotOptimize(m.primary.overall.rmse_mm);
  }
  state.counters["rows/s"] = benchmark::Counter(1e6, benchmark::Counter::kIsIterationInvariantRate);
  clock.stop_and_report(state);
}

BENCHMARK(BM_ParseTelemetry)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Align)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Metrics)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AlignAndMetrics)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeFromCsvText)->Unit(benchmark::kMillisecond);

}  // namespace

// `magnav_bench_analysis --write-log PATH` writes the million-row log for the whole-process
// comparison in scripts/bench.sh (magnav analyze vs its pandas + scipy peer on the same file); otherwise
// the Google Benchmark main.
// `--analyze-ms PATH` prints the milliseconds one analysis of the log at PATH takes in this
// process (read, parse, align, metrics, as `magnav analyze` does them before writing), for
// scripts/bench.sh's in-process pairing with its same-work peer (bench/pandas_peer.py times
// its own read, projection and numbers the same way, its writing left out as here): one
// analysis, the first, from fresh memory, as a user's process does it.
// `--read-ms PATH` prints "BYTES MS": the file's size and the median milliseconds of 5 reads
// of the whole file at PATH into memory (after one not counted: from the page cache), the
// floor under any reader of it.
int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--read-ms") {
    std::vector<double> ms;
    std::size_t bytes = 0;
    for (int k = 0; k < 6; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      std::FILE* f = std::fopen(argv[2], "rb");
      if (!f) {
        std::fprintf(stderr, "magnav_bench_analysis: cannot open %s\n", argv[2]);
        return 2;
      }
      static std::vector<char> buf(std::size_t{1} << 20);
      bytes = 0;
      for (std::size_t got; (got = std::fread(buf.data(), 1, buf.size(), f)) > 0;) bytes += got;
      std::fclose(f);
      if (k > 0) ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("%zu %.3f\n", bytes, ms[ms.size() / 2]);
    return 0;
  }
  if (argc == 3 && std::string(argv[1]) == "--write-log") {
    magnav::write_file_atomically(argv[2], million_row_csv());
    return 0;
  }
  magnav::reuse_freed_memory_for_big_buffers();  // as magnav analyze sets it
  if (argc == 3 && std::string(argv[1]) == "--analyze-ms") {
    try {
      magnav::AnalysisOptions options;
      options.align.keep_pose = false;  // as analyze without figures
      const auto t0 = std::chrono::steady_clock::now();
      const magnav::AnalysedRun run = magnav::analyze_run(magnav::AnalysisInput::file(argv[2]), paper(), options);
      const auto t1 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(run.metrics.primary.overall.rmse_mm);
      std::printf("%.3f\n", std::chrono::duration<double, std::milli>(t1 - t0).count());
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "magnav_bench_analysis: %s\n", e.what());
      return 2;
    }
  }
  return magnav::bench::run_registered_benchmarks(argc, argv);
}
