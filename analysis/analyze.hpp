// The whole analysis of one run: telemetry (file or table) + track -> RunMetrics.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "analysis/align.hpp"
#include "analysis/metrics.hpp"
#include "analysis/route_taken.hpp"
#include "core/declared_field.hpp"

namespace magnav {

struct AnalysisOptions {
  AlignOptions align;
  MetricsOptions metrics;
  // NEW=OLD: the log's column OLD read as NEW (see TelemetryReadOptions::renames).
  std::vector<std::pair<std::string, std::string>> renames;
  std::string topic;        // a bag's pose topic; "": the one topic whose messages carry a pose
  std::string frame;        // a bag's transform-tree path "PARENT:CHILD", read instead of a pose topic
  std::string pitch_topic;  // a bag's IMU topic, whose pitch becomes pitch_deg
  // A track with junctions: the plan and where the route ends (scoring_route).
  RouteRequest route;
  // The cores the analysis may use: the reading, the alignment and the metrics of a long
  // log share their work out over two where this allows (analyze_run sets each stage's).
  Parallelism parallelism;
};

// analyze's options that are one value each, declared once (core/declared_field.hpp) for
// the CLI (`--lost-threshold-mm`), Python (`lost_threshold_mm=`) and docs/options.md.
std::span<const DeclaredField<AnalysisOptions>> analysis_option_fields();

struct AnalysedRun {
  AlignedRun aligned;
  RunMetrics metrics;                      // once scored (metrics.route is `route`)
  Track scored_along;                      // the track, or on one with junctions the route (scoring_route)
  std::optional<RunMetrics::Route> route;  // on a track with junctions: planned and driven
};

// A run's log, wherever it is: a file (a telemetry CSV), a table, or columns where they lie
// (a Python caller's arrays). A table's and a view's columns carry the CSV's names and unit
// suffixes, renamed and converted as a file's are; a file is read for the columns the
// alignment reads only.
struct AnalysisInput {
  enum class Kind { file, table, view };
  Kind kind = Kind::file;
  std::string source;                     // the file, or the name messages give the log
  const TelemetryTable* table = nullptr;  // Kind::table: borrowed for the call
  TelemetryView view;                     // Kind::view
  static AnalysisInput file(std::string path) { return {Kind::file, std::move(path), nullptr, {}}; }
  static AnalysisInput of_table(const TelemetryTable& t, std::string source) {
    return {Kind::table, std::move(source), &t, {}};
  }
  static AnalysisInput of_view(TelemetryView v, std::string source) {
    return {Kind::view, std::move(source), nullptr, std::move(v)};
  }
};

// How far the analysis goes: the logs aligned only (a caller that draws or records the
// samples and needs no figures), or scored too.
enum class AnalysisStage { aligned, scored };

// What a caller of analyze_runs hears, may refuse, and does beside the scoring. Each may be
// empty; i is the input's index.
struct AnalysisHooks {
  std::function<void(std::size_t i)> reading;  // before input i is read
  // Input i aligned, no input yet scored: a caller notes what the log left out, or throws
  // InputError to refuse it before anything is scored or written.
  std::function<void(std::size_t i, const AnalysedRun&)> aligned;
  // Work that reads run i's aligned samples (analyze writes deviation.csv), done while its
  // metrics are computed, on a second core where the options allow.
  std::function<void(std::size_t i, const AnalysedRun&)> beside_scoring;
};

// The one way into the analysis: each input read, on a track with junctions the route it
// drove found (scoring_route; metrics.route says it), aligned along what it is scored along,
// then scored. Every input is aligned before any is scored, so a log that cannot be scored
// is refused before a caller writes anything: only the alignment refuses (InputError naming
// the input's source). `options`: one for every input, or one each.
std::vector<AnalysedRun> analyze_runs(std::span<const AnalysisInput> inputs, const Track& track,
                                      std::span<const AnalysisOptions> options, const AnalysisHooks& hooks = {},
                                      AnalysisStage through = AnalysisStage::scored);
// One input: analyze_runs of it alone.
AnalysedRun analyze_run(const AnalysisInput& input, const Track& track, const AnalysisOptions& options,
                        AnalysisStage through = AnalysisStage::scored);

}  // namespace magnav
