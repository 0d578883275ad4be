#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "analysis/analyze.hpp"
#include "analysis/check_report.hpp"
#include "analysis/limits.hpp"
#include "analysis/metric_paths.hpp"
#include "analysis/metric_registry.hpp"
#include "analysis/metrics_json.hpp"
#include "analysis/report.hpp"
#include "core/error.hpp"
#include "core/json_path.hpp"
#include "core/track_file.hpp"
#include "tests/support/analysis_calls.hpp"
#include "tests/support/synthetic_log.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

using test::make_log;
using test::paper_track;
using test::SyntheticLog;

RunMetrics analyze(const TelemetryTable& log, AnalysisOptions opt = {}) {
  return test::analyze_table(log, paper_track(), opt, "synthetic.csv");
}

TEST(Analysis, ConstantOffsetGivesRmseDAndIaeDT) {
  const double d = 2.5;
  SyntheticLog spec;
  spec.e_true = [d](double, double) { return d; };
  TelemetryTable log = make_log(paper_track(), spec);
  RunMetrics m = analyze(log);
  double T = log.columns[0].back() - log.columns[0].front();
  EXPECT_EQ(m.status, RunStatus::completed);
  EXPECT_NEAR(*m.primary.overall.rmse_mm, d, 1e-12);
  EXPECT_NEAR(m.primary.overall.abs_integral, d * T, 1e-9);
  EXPECT_NEAR(*m.primary.overall.max_abs_mm, d, 1e-12);
  for (const SegmentMetrics& s : m.primary.segments) {
    EXPECT_NEAR(*s.stats.max_abs_mm, d, 1e-12) << s.name;
    EXPECT_NEAR(*s.stats.rmse_mm, d, 1e-12) << s.name;
    EXPECT_NEAR(*s.stats.mean_abs_mm, d, 1e-12) << s.name;
  }
  EXPECT_NEAR(*m.primary.kind(RegionKind::curve).steady_state_mm, d, 1e-12);
  EXPECT_EQ(m.primary.channel, Channel::truth);
  EXPECT_EQ(m.samples_used, log.rows());
  // No pitch column: its source is null, not "", and reads back as none.
  const nlohmann::json j = metrics_to_json(m, RunInputs{});
  EXPECT_TRUE(j["pitch"]["source"].is_null());
  EXPECT_EQ(metrics_from_json(j, "m.json", nullptr).pitch_source, "");
}

// The figure-eight's two loops turn opposite ways; a robot that sits a steady offset
// outside each sits +d in one loop and -d in the other. Each curve's steady state is its
// own offset, and the kind's is their span-weighted mean: it must not cancel to 0.
TEST(Analysis, CurvesTurningOppositeWaysDoNotCancelInTheSteadyState) {
  const Track track = load_track_file(test::source_path("scenarios/tracks/figure-eight.json"));
  const auto loop_of = [&](double s) -> int {
    for (const TrackRegion& r : track.regions) {
      if (r.kind == RegionKind::curve && s >= r.s_start_mm && s < r.s_end_mm) return r.name == "right loop" ? 1 : 2;
    }
    return 0;
  };
  for (const auto& [right, left] : {std::pair{1.0, -1.0}, std::pair{2.0, -0.5}, std::pair{-0.7, 0.3}}) {
    SyntheticLog spec;
    spec.pose = true;
    spec.e_true = [&, right = right, left = left](double s, double) {
      const int loop = loop_of(s);
      return loop == 1 ? right : loop == 2 ? left : 0.0;
    };
    const RunMetrics m = test::analyze_table(make_log(track, spec), track, {}, "figure-eight.csv");
    double weighted = 0.0, span = 0.0;
    int curves = 0;
    for (const SegmentMetrics& seg : m.primary.segments) {
      if (seg.kind != RegionKind::curve) continue;
      ++curves;
      const double offset = seg.name == "right loop" ? right : left;
      ASSERT_TRUE(seg.steady_state_mm) << seg.name;
      EXPECT_NEAR(*seg.steady_state_mm, std::abs(offset), 1e-6) << seg.name;
      // The steady part of a loop at 140 mm/s: (its length - the skip) / speed.
      const double t = (seg.s_end_mm - seg.s_start_mm - 150.0) / 140.0;
      weighted += std::abs(offset) * t, span += t;
    }
    ASSERT_EQ(curves, 2);
    ASSERT_TRUE(m.primary.kind(RegionKind::curve).steady_state_mm);
    // Spans from the samples, 0.7 mm apart, against the loops' lengths: to a sample's share.
    EXPECT_NEAR(*m.primary.kind(RegionKind::curve).steady_state_mm, weighted / span, 1e-3) << right << " / " << left;
    EXPECT_GE(*m.primary.kind(RegionKind::curve).steady_state_mm, std::min(std::abs(right), std::abs(left)) - 1e-9);
  }
}

TEST(Analysis, SinusoidOverWholePeriodsGivesAOverRoot2) {
  const double A = 3.0, period = 0.5;
  SyntheticLog spec;
  spec.e_true = [&](double, double t) { return A * std::sin(2 * kPi * t / period); };
  // 2742 mm at 140 mm/s is 19.586 s: stop on a whole number of periods.
  spec.s_end_mm = 140.0 * std::floor(2742.0 / 140.0 / period) * period;
  RunMetrics m = analyze(make_log(paper_track(), spec));
  EXPECT_NEAR(*m.primary.overall.rmse_mm, A / std::sqrt(2.0), 1e-9);
  // Mean |sin| = 2/pi; the trapezoid of samples 100 per period is close, not exact.
  EXPECT_NEAR(*m.primary.overall.mean_abs_mm, 2 * A / kPi, 1e-3);
  EXPECT_NEAR(*m.primary.overall.max_abs_mm, A, 1e-3);
}

TEST(Analysis, AStepAtAKnownSLandsInTheRightRegion) {
  SyntheticLog spec;
  spec.e_true = [](double s, double) { return s >= 700 && s <= 710 ? -5.0 : 0.5; };
  RunMetrics m = analyze(make_log(paper_track(), spec));
  EXPECT_NEAR(*m.primary.kind(RegionKind::straight).stats.max_abs_mm, 5.0, 1e-12);
  EXPECT_NEAR(*m.primary.kind(RegionKind::turn90).stats.max_abs_mm, 0.5, 1e-12);
  EXPECT_NEAR(*m.primary.kind(RegionKind::light_zone).stats.max_abs_mm, 0.5, 1e-12);
  for (const SegmentMetrics& s : m.primary.segments) {
    EXPECT_NEAR(*s.stats.max_abs_mm, s.name == "straight B" ? 5.0 : 0.5, 1e-12) << s.name;
  }
}

TEST(Analysis, IrregularTimeStepsKeepIaeExact) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.001, 0.03);
  std::vector<double> steps(20000);
  for (double& s : steps) s = u(rng);
  SyntheticLog spec;
  spec.step_s = [&](int i) { return steps[i]; };
  const double a = 0.3;  // a ramp: the trapezoid is exact for linear pieces
  spec.e_true = [a](double, double t) { return a * t; };
  TelemetryTable log = make_log(paper_track(), spec);
  double T = log.columns[0].back();
  RunMetrics m = analyze(log);
  EXPECT_NEAR(m.primary.overall.abs_integral, a * T * T / 2, 1e-9);
  // And a sign change inside a step is integrated as two triangles, not averaged away.
  spec.e_true = [](double, double t) { return std::fmod(t, 2.0) < 1.0 ? 1.0 : -1.0; };
  spec.step_s = [](int) { return 0.25; };
  TelemetryTable sq = make_log(paper_track(), spec);
  RunMetrics ms = analyze(sq);
  double Tsq = sq.columns[0].back();
  // Each switch step of 0.25 s from +1 to -1 contributes two triangles of 0.0625 mm s.
  int switches = 0;
  for (std::size_t i = 1; i < sq.rows(); ++i) switches += sq.columns[2][i] != sq.columns[2][i - 1];
  EXPECT_NEAR(ms.primary.overall.abs_integral, Tsq - switches * 0.25 + switches * 0.125, 1e-9);
}

TEST(Analysis, ARunThatStopsInTheLightZoneIsTrackLostWithLaterWindowsNull) {
  SyntheticLog spec;
  spec.s_end_mm = 812;
  spec.e_true = [](double, double) { return 1.0; };
  RunMetrics m = analyze(make_log(paper_track(), spec));
  EXPECT_EQ(m.status, RunStatus::track_lost);
  EXPECT_NEAR(m.distance_mm, 812, 0.8);
  EXPECT_TRUE(m.primary.kind(RegionKind::turn90).stats.max_abs_mm.has_value());
  EXPECT_FALSE(m.primary.kind(RegionKind::curve).stats.max_abs_mm.has_value());
  EXPECT_FALSE(m.primary.kind(RegionKind::curve).steady_state_mm.has_value());
  nlohmann::json j = metrics_to_json(m, {"ir", "a.csv", "paper.json"});
  EXPECT_TRUE(j["by_kind"]["curve"]["steady_state_mm"].is_null());
  EXPECT_TRUE(j["by_kind"]["curve"]["max_abs_mm"].is_null());
  EXPECT_FALSE(j["by_kind"]["turn90"]["max_abs_mm"].is_null());
  EXPECT_EQ(j["segments"][6]["name"], "curve");
  EXPECT_TRUE(j["segments"][6]["rmse_mm"].is_null());
}

TEST(Analysis, LineLostLongEnoughEndsTheRunAtTheOnset) {
  SyntheticLog spec;
  // Drifts off the line after s = 800 mm at 50 mm/s.
  spec.e_true = [](double s, double) { return s < 800 ? 1.0 : 1.0 + (s - 800) / 140 * 50; };
  RunMetrics m = analyze(make_log(paper_track(), spec));
  EXPECT_EQ(m.status, RunStatus::track_lost);
  // |e| passes 40 mm at s = 800 + 39/50*140 = 909 mm.
  EXPECT_NEAR(m.distance_mm, 909.2, 1.0);
  EXPECT_LE(*m.primary.overall.max_abs_mm, 40.0 + 1e-9);
  // A short excursion (shorter than lost_time_s) is not a loss.
  spec.e_true = [](double s, double) { return s > 600 && s < 650 ? 60.0 : 1.0; };
  EXPECT_EQ(analyze(make_log(paper_track(), spec)).status, RunStatus::completed);
}

// Logs of the kinds the readers must agree on: both channels with pitch, a run that loses
// the line, and a log without a clock (sampled by distance).
std::vector<TelemetryTable> logs_of_every_kind() {
  SyntheticLog both, lost, clockless;
  both.e_true = [](double s, double) { return 3 * std::sin(s / 90); };
  both.e_est = [](double s, double) { return 2.5 * std::sin(s / 90 + 0.1); };
  both.pitch_deg = [](double t) { return 0.4 * std::sin(t); };
  lost.e_true = [](double s, double) { return s < 800 ? 1.0 : 1.0 + (s - 800) / 140 * 50; };
  clockless.e_true = [](double s, double) { return std::cos(s / 80); };
  std::vector<TelemetryTable> logs = {make_log(paper_track(), both), make_log(paper_track(), lost),
                                      make_log(paper_track(), clockless)};
  TelemetryTable& untimed = logs.back();
  const auto t = std::find(untimed.names.begin(), untimed.names.end(), "t_s") - untimed.names.begin();
  untimed.names.erase(untimed.names.begin() + t);
  untimed.columns.erase(untimed.columns.begin() + t);
  return logs;
}

// analyze_runs aligns every input before it scores any: the hooks hear each input read and
// aligned, in order, before any work beside a scoring; each input's own options are its
// (the channel), and each run is what analyze_run gives for it alone. A refusal from the
// aligned hook stops the analysis before anything is scored.
TEST(AnalyzeRuns, EveryInputIsAlignedBeforeAnyIsScoredWithItsOwnOptions) {
  const std::vector<TelemetryTable> logs = logs_of_every_kind();
  std::vector<AnalysisInput> inputs;
  for (std::size_t i = 0; i < logs.size(); ++i)
    inputs.push_back(AnalysisInput::of_table(logs[i], "log" + std::to_string(i)));
  std::vector<AnalysisOptions> options(logs.size());
  options[1].metrics.steady_skip_mm = 50.0;  // each input's options its own
  for (const int threads : {1, 2}) {
    for (AnalysisOptions& o : options) o.parallelism.threads = threads;
    std::vector<std::string> heard;
    AnalysisHooks hooks;
    hooks.reading = [&](std::size_t i) { heard.push_back("read " + std::to_string(i)); };
    hooks.aligned = [&](std::size_t i, const AnalysedRun& a) {
      EXPECT_FALSE(a.aligned.t_s.empty() && a.aligned.s_mm.empty());
      heard.push_back("aligned " + std::to_string(i));
    };
    // Beside a scoring (on another thread with two), each joined before the next input.
    hooks.beside_scoring = [&](std::size_t i, const AnalysedRun& a) {
      EXPECT_FALSE(a.aligned.s_mm.empty());
      heard.push_back("beside " + std::to_string(i));
    };
    const std::vector<AnalysedRun> runs = analyze_runs(inputs, paper_track(), options, hooks);
    EXPECT_EQ(heard, (std::vector<std::string>{"read 0", "aligned 0", "read 1", "aligned 1", "read 2", "aligned 2",
                                               "beside 0", "beside 1", "beside 2"}));
    ASSERT_EQ(runs.size(), logs.size());
    EXPECT_EQ(runs[0].metrics.gates.metrics.steady_skip_mm, AnalysisOptions{}.metrics.steady_skip_mm);
    EXPECT_EQ(runs[1].metrics.gates.metrics.steady_skip_mm, 50.0);
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const RunMetrics alone = analyze_run(inputs[i], paper_track(), options[i]).metrics;
      EXPECT_EQ(metrics_to_json(runs[i].metrics, {}), metrics_to_json(alone, {})) << "log " << i;
    }
  }
  AnalysisHooks refusing;
  int scored = 0;
  refusing.aligned = [](std::size_t i, const AnalysedRun&) {
    if (i == 1) throw InputError("log1: refused");
  };
  refusing.beside_scoring = [&](std::size_t, const AnalysedRun&) { ++scored; };
  EXPECT_THROW(analyze_runs(inputs, paper_track(), options, refusing), InputError);
  EXPECT_EQ(scored, 0);
  EXPECT_THROW(analyze_runs(inputs, paper_track(), std::span(options).first(2)), std::logic_error);
}

// The registry's readings are metrics.json's: for runs that complete, get lost or have no
// clock, every headline entry reads from RunMetrics what the file holds at its path (null
// where it has none), and a lower-is-better figure is an error, a higher-is-better one a reach.
TEST(MetricRegistry, EveryEntryReadsWhatMetricsJsonWritesAtItsPath) {
  std::size_t checked = 0;
  for (const TelemetryTable& log : logs_of_every_kind()) {
    const RunMetrics m = analyze(log);
    const nlohmann::json j = metrics_to_json(m, {"run", "run.csv", "paper.json"});
    for (const MetricInfo& info : headline_metrics()) {
      const nlohmann::json* at = json_at(j, std::string(info.path));
      ASSERT_NE(at, nullptr) << info.path;
      const std::optional<double> v = info.read(m);
      if (at->is_null()) {
        EXPECT_FALSE(v.has_value()) << info.path;
      } else {
        ASSERT_TRUE(v.has_value()) << info.path;
        EXPECT_EQ(*v, at->get<double>()) << info.path;
        ++checked;
      }
      EXPECT_EQ(find_metric(info.path), &info);
      EXPECT_EQ(info.better == Better::higher, info.path == "distance_mm") << info.path;
    }
  }
  EXPECT_GT(checked, 2 * headline_metrics().size()) << "most entries hold a number in some run";
  EXPECT_EQ(find_metric("overall.nonsense"), nullptr);
}

// Every numeric figure of metrics.json outside its lists, by path, reads from RunMetrics
// what the document holds (null as none), for runs with both channels, lost, clockless and
// on a loop; a path the document has not, or a string, resolves to nothing.
TEST(MetricPaths, EveryFigureOfTheDocumentReadsTheSameFromTheMetrics) {
  std::size_t checked = 0;
  for (const TelemetryTable& log : logs_of_every_kind()) {
    const RunMetrics m = analyze(log);
    const nlohmann::json j = metrics_to_json(m, {"run", "run.csv", "paper.json"});
    const std::function<void(const nlohmann::json&, const std::string&)> walk = [&](const nlohmann::json& v,
                                                                                    const std::string& path) {
      if (v.is_object()) {
        for (const auto& [key, child] : v.items()) walk(child, path.empty() ? key : path + "." + key);
        return;
      }
      if (!v.is_number() && !v.is_null()) return;
      if (v.is_null() && path == "heading_error") return;  // no heading logged: the whole object is null
      if (v.is_null() && path == "pitch.source") return;   // a column's name, null without one: no figure
      const auto figure = run_figure_at(path);
      ASSERT_TRUE(figure.has_value()) << path;
      const std::optional<double> x = (*figure)(m);
      if (v.is_null()) {
        EXPECT_FALSE(x.has_value()) << path;
      } else {
        ASSERT_TRUE(x.has_value()) << path;
        EXPECT_EQ(*x, v.get<double>()) << path;
        ++checked;
      }
    };
    for (const char* key :
         {"distance_mm", "max_s_mm", "duration_s", "pitch", "heading_error", "overall", "by_kind", "by_channel"}) {
      if (j.contains(key)) walk(j[key], key);
    }
  }
  EXPECT_GT(checked, 200u);
  for (const char* nowhere : {"overall.nonsense", "by_kind.straight.steady_state_mm", "by_kind.bend.max_abs_mm",
                              "by_channel.guess.overall.rmse_mm", "pitch.source", "segments.0.rmse_mm"}) {
    EXPECT_FALSE(run_figure_at(nowhere).has_value()) << nowhere;
  }
}

// scored_end, where the figures stop: the scored samples are exactly the samples on the
// track before it, and it is the first on the track after them (or the run's end).
TEST(Analysis, ScoredEndBoundsExactlyTheScoredSamples) {
  SyntheticLog lost, completed;
  lost.e_true = [](double s, double) { return s < 800 ? 1.0 : 1.0 + (s - 800) / 140 * 50; };
  completed.e_true = [](double s, double) { return std::sin(s / 50); };
  for (const SyntheticLog& spec : {lost, completed}) {
    const TelemetryTable log = make_log(paper_track(), spec);
    const AlignedRun run = align_telemetry(log, paper_track(), AlignOptions{}, "synthetic.csv");
    const RunMetrics m = compute_run_metrics(run, paper_track(), MetricsOptions{});
    std::size_t on_before = 0;
    for (std::size_t i = 0; i < m.scored_end; ++i) on_before += run.place[i] == Placement::on_track;
    EXPECT_EQ(on_before, m.samples_scored);
    EXPECT_TRUE(m.scored_end == run.place.size() || run.place[m.scored_end] == Placement::on_track);
    if (m.status == RunStatus::completed)
      EXPECT_EQ(m.samples_scored, m.samples_used);
    else
      EXPECT_LT(m.scored_end, run.place.size()) << "a loss stops the scoring before the log ends";
  }
}

TEST(Analysis, FallIsDetectedFromPitch) {
  SyntheticLog spec;
  spec.e_true = [](double s, double) { return std::sin(s / 50); };
  spec.pitch_deg = [](double t) { return t < 5 ? 0.5 * std::sin(t) : 50.0; };
  RunMetrics m = analyze(make_log(paper_track(), spec));
  EXPECT_EQ(m.status, RunStatus::fell);
  EXPECT_NEAR(m.distance_mm, 700, 1.0);
  EXPECT_NEAR(*m.pitch_max_abs_deg, 50.0, 1e-12);
}

TEST(Analysis, PitchStdOverTheRun) {
  SyntheticLog spec;
  spec.e_true = [](double s, double) { return std::sin(s / 50); };
  spec.pitch_deg = [](double t) { return 0.8 * std::sin(2 * kPi * t); };
  spec.s_end_mm = 140.0 * 19;
  RunMetrics m = analyze(make_log(paper_track(), spec));
  EXPECT_NEAR(*m.pitch_std_deg, 0.8 / std::sqrt(2.0), 1e-3);
}

TEST(Analysis, PoseIsAlignedByProjection) {
  SyntheticLog spec;
  spec.pose = true;
  spec.truth = false;
  spec.e_true = [](double s, double) { return 3.0 * std::sin(s / 100.0); };
  TelemetryTable log = make_log(paper_track(), spec);
  RunMetrics m = analyze(log);
  EXPECT_EQ(m.status, RunStatus::completed);
  EXPECT_EQ(m.s_source, "pose");
  EXPECT_EQ(m.samples_used, log.rows());
  // Away from the vertices the projection recovers e exactly.
  for (const SegmentMetrics& s : m.primary.segments) {
    if (s.kind == RegionKind::straight) {
      EXPECT_LE(*s.stats.max_abs_mm, 3.0 + 1e-9) << s.name;
    }
  }
  EXPECT_NEAR(*m.primary.overall.rmse_mm, 3.0 / std::sqrt(2.0), 0.05);
}

TEST(Analysis, ARobotLogWithOnlyOdometryMatchesTheFullLog) {
  SyntheticLog spec;
  spec.pose = true;
  spec.estimate = true;
  spec.e_est = [](double s, double t) { return 2.0 * std::sin(s / 70.0) + 0.3 * std::cos(7 * t); };
  TelemetryTable full = make_log(paper_track(), spec);
  TelemetryTable reduced;
  for (const char* c : {"t_s", "s_odom_mm", "e_est_mm"}) {
    reduced.names.push_back(c);
    reduced.columns.push_back(*full.column(c));
  }
  AnalysisOptions opt;
  opt.align.channel = ErrorChannel::estimated;
  RunMetrics a = analyze(full, opt), b = analyze(reduced, opt);
  EXPECT_EQ(a.s_source, "pose");
  EXPECT_EQ(b.s_source, "s_odom_mm");
  EXPECT_EQ(b.primary.channel, Channel::estimated);
  EXPECT_NEAR(*a.primary.overall.rmse_mm, *b.primary.overall.rmse_mm, 1e-9);
  EXPECT_NEAR(a.primary.overall.abs_integral, b.primary.overall.abs_integral, 1e-9);
  ASSERT_EQ(a.primary.segments.size(), b.primary.segments.size());
  for (std::size_t i = 0; i < a.primary.segments.size(); ++i) {
    EXPECT_NEAR(*a.primary.segments[i].stats.max_abs_mm, *b.primary.segments[i].stats.max_abs_mm, 1e-9);
    EXPECT_EQ(a.primary.segments[i].stats.samples, b.primary.segments[i].stats.samples);
  }
  EXPECT_EQ(a.status, b.status);
  // The full log also reports the other channel beside it.
  ASSERT_TRUE(a.other.has_value());
  EXPECT_EQ(a.other->channel, Channel::truth);
}

std::string refusal(const TelemetryTable& log, const Track& track, AnalysisOptions opt = {}) {
  try {
    test::analyze_table(log, track, opt, "bad.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A robot's log of its axle (x, y, heading) and its sensor `lead_mm` ahead along the
// heading, every 5 ms at 140 mm/s from s = 0 until the sensor reaches the line's end: the
// axle at `axle_at(s)` with the heading `heading_at(s)`.
TelemetryTable axle_and_sensor_log(const Track& track, double lead_mm, const std::function<Vec2(double)>& axle_at,
                                   const std::function<double(double)>& heading_at, bool with_sensor, bool with_axle) {
  TelemetryTable t;
  const int ct = t.add_column("t_s"), ch = t.add_column("heading_rad");
  const int cx = with_axle ? t.add_column("x_mm") : -1, cy = with_axle ? t.add_column("y_mm") : -1;
  const int csx = with_sensor ? t.add_column("sx_mm") : -1, csy = with_sensor ? t.add_column("sy_mm") : -1;
  for (double time = 0.0, s = 0.0; s <= track.length_mm - lead_mm; time += 0.005, s = 140.0 * time) {
    const Vec2 a = axle_at(s);
    const double h = heading_at(s);
    const Vec2 q = a + lead_mm * Vec2{std::cos(h), std::sin(h)};
    t.columns[ct].push_back(time);
    t.columns[ch].push_back(h);
    if (with_axle) t.columns[cx].push_back(a.x_mm), t.columns[cy].push_back(a.y_mm);
    if (with_sensor) t.columns[csx].push_back(q.x_mm), t.columns[csy].push_back(q.y_mm);
  }
  return t;
}

// The heading is the robot's, so it is taken against the line where the axle is: a robot
// whose axle drives exactly on the line reads 0, on straights, round curves and past sharp
// corners, though its sensor ahead sees the line turn away (the tangent at the sensor's
// point is atan(lead / R) off on a curve of radius R).
TEST(Analysis, ARobotDrivingOnTheLineHasNoHeadingError) {
  const Track eight = load_track_file(test::source_path("scenarios/tracks/figure-eight.json"));
  for (const Track* track : {&paper_track(), &eight}) {
    const auto on_line = [&](double s) { return track_pose_at(*track, s).position; };
    const auto tangent = [&](double s) { return track_pose_at(*track, s).heading_rad; };
    for (bool with_axle : {true, false}) {
      AnalysisOptions opt;
      opt.align.sensor_lead_mm = with_axle ? 0.0 : 80.0;  // a sensor's log alone: the axle this far behind
      const RunMetrics m = test::analyze_table(axle_and_sensor_log(*track, 80.0, on_line, tangent, true, with_axle),
                                               *track, opt, "on-line.csv");
      ASSERT_TRUE(m.heading && m.heading->max_abs_deg) << track->name;
      EXPECT_EQ(m.heading->at, HeadingPoint::axle);
      EXPECT_LT(*m.heading->max_abs_deg, 1e-6)
          << track->name << (with_axle ? " (axle logged)" : " (axle from the lead)");
    }
  }
  // On a circle with the sensor on the line, the axle runs round the concentric circle
  // it cuts inside (radius sqrt(R^2 - lead^2)), heading along its own motion: 0 again.
  const double R = 400.0, lead = 80.0, r = std::sqrt(R * R - lead * lead), phi = std::asin(lead / R);
  Track circle = build_track("circle", Pose2{{0.0, 0.0}, 0.0}, {PieceSpec{PieceKind::arc, 2.0 * kPi * R, 2.0 * kPi}});
  circle.closed = true;
  const auto inner = [&](double s) {
    const double a = s / R - phi;  // the axle's angle round the centre (0, R), behind the sensor's
    return Vec2{r * std::sin(a), R - r * std::cos(a)};
  };
  const RunMetrics m = test::analyze_table(axle_and_sensor_log(
                                               circle, lead, inner, [&](double s) { return s / R - phi; }, true, true),
                                           circle, {}, "circle.csv");
  ASSERT_TRUE(m.heading && m.heading->max_abs_deg);
  EXPECT_LT(*m.heading->max_abs_deg, 1e-6);
  EXPECT_LT(*m.primary.overall.max_abs_mm, 1e-6);  // and the sensor on the line
}

// A log of the axle's pose alone, with the sensor's lead given, is scored where the sensor
// is: the same figures as the log of both points; without the lead it is scored at the
// axle, which trails the sensor by the lead and so ends short of the line's end.
TEST(Analysis, AnAxlePoseWithASensorLeadIsScoredAtTheSensor) {
  const Track& track = paper_track();
  const auto weave = [&](double s) {
    const Pose2 p = track_pose_at(track, s);
    return p.position + 2.0 * std::sin(s / 90.0) * left_normal(p.heading_rad);
  };
  const auto heading = [&](double s) { return track_pose_at(track, s).heading_rad + 0.02 * std::cos(s / 90.0); };
  const RunMetrics both =
      test::analyze_table(axle_and_sensor_log(track, 80.0, weave, heading, true, true), track, {}, "both.csv");
  AnalysisOptions lead;
  lead.align.sensor_lead_mm = 80.0;
  const TelemetryTable axle_only = axle_and_sensor_log(track, 80.0, weave, heading, false, true);
  const RunMetrics led = test::analyze_table(axle_only, track, lead, "axle.csv");
  EXPECT_EQ(both.status, RunStatus::completed);
  EXPECT_EQ(led.status, both.status);
  EXPECT_EQ(led.outside.before_start, both.outside.before_start);
  EXPECT_NEAR(*led.primary.overall.rmse_mm, *both.primary.overall.rmse_mm, 1e-9);
  EXPECT_NEAR(*led.primary.overall.max_abs_mm, *both.primary.overall.max_abs_mm, 1e-9);
  EXPECT_NEAR(*led.heading->rms_deg, *both.heading->rms_deg, 1e-9);
  const RunMetrics at_axle = test::analyze_table(axle_only, track, {}, "axle.csv");
  EXPECT_EQ(at_axle.status, RunStatus::track_lost);
  EXPECT_NEAR(at_axle.max_s_mm, track.length_mm - 80.0, 1.0);
  // Without a heading there is nothing to lead along: refused, saying what would do.
  TelemetryTable no_heading = axle_only;
  no_heading.names.erase(no_heading.names.begin() + 1);
  no_heading.columns.erase(no_heading.columns.begin() + 1);
  EXPECT_NE(refusal(no_heading, track, lead).find("heading_rad"), std::string::npos);
}

TEST(Analysis, RefusesLogsItCannotTrust) {
  SyntheticLog spec;
  spec.s_end_mm = 3;  // a handful of samples
  EXPECT_NE(refusal(make_log(paper_track(), spec), paper_track()).find("bad.csv: too few samples"), std::string::npos);

  SyntheticLog ms;
  ms.dt_s = 5.0;  // milliseconds written into t_s
  ms.speed_mm_s = 0.14;
  EXPECT_NE(
      refusal(make_log(paper_track(), ms), paper_track()).find("is the clock in milliseconds? name the column t_ms"),
      std::string::npos);

  SyntheticLog posed;
  posed.pose = true;
  Track eight = load_track_file(test::source_path("scenarios/tracks/figure-eight.json"));
  std::string err = refusal(make_log(paper_track(), posed), eight);
  EXPECT_NE(err.find("is this the right track?"), std::string::npos) << err;

  SyntheticLog far;
  far.speed_mm_s = 700;  // 5x the track length in the same time
  far.s_end_mm = 2742 * 5;
  EXPECT_NE(refusal(make_log(paper_track(), far), paper_track()).find("is this the right track?"), std::string::npos);

  SyntheticLog no_est;
  AnalysisOptions opt;
  opt.align.channel = ErrorChannel::estimated;
  EXPECT_NE(refusal(make_log(paper_track(), no_est), paper_track(), opt).find("no e_est_mm column"), std::string::npos);
}

TEST(Analysis, TableCellsAreDerivedFromTheData) {
  SyntheticLog ok;
  ok.e_true = [](double s, double) { return s > 400 && s < 420 ? 9.0 : 0.5; };
  SyntheticLog ir;
  ir.s_end_mm = 812;
  ir.e_true = [](double s, double) { return s > 380 && s < 390 ? -17.0 : 1.7; };
  std::vector<RunMetrics> runs = {analyze(make_log(paper_track(), ir)), analyze(make_log(paper_track(), ok))};
  ResultsTable t = build_results_table(runs, {"IR Optical (Control)", "Magnetic (Proposed)"}, paper_track());
  auto cell = [&](const std::string& metric, int run) {
    for (std::size_t r = 0; r < t.metric_names.size(); ++r) {
      if (t.metric_names[r] == metric) return t.cells[r][run];
    }
    return std::string("?");
  };
  EXPECT_EQ(cell("Max Error: Straightaway", 0), "±1.7 mm");
  EXPECT_EQ(cell("Max Error: 90° Turn", 0), "17.0 mm");
  EXPECT_EQ(cell("Max Error: Light Zone", 0), "Track lost (failed)");
  EXPECT_EQ(cell("Steady-State Curve Error", 0), "N/A (failed prior)");
  EXPECT_EQ(cell("Overall RMSE", 0), "N/A (incomplete run)");
  EXPECT_EQ(cell("Completion Status", 0), "Aborted at 812 mm");
  EXPECT_EQ(cell("Max Error: 90° Turn", 1), "9.0 mm");
  EXPECT_EQ(cell("Steady-State Curve Error", 1), "0.5 mm");
  EXPECT_EQ(cell("Completion Status", 1), "Completed (2742 mm)");
  std::string tex = table_to_latex(t);
  EXPECT_NE(tex.find("\\begin{tabular}{|l|c|c|}"), std::string::npos);
  EXPECT_NE(tex.find("$\\pm 1.7$ mm"), std::string::npos);
  EXPECT_NE(tex.find("90$^{\\circ}$ Turn"), std::string::npos);
  std::string md = table_to_markdown(t);
  EXPECT_NE(md.find("| Completion Status | Aborted at 812 mm | Completed (2742 mm) |"), std::string::npos) << md;
  EXPECT_NE(table_to_csv(t).find("metric,IR Optical (Control),Magnetic (Proposed)"), std::string::npos);
}

// metrics.json reads back into the same metrics: writing what was read gives the same
// document, for a completed run with both channels and for a lost one with null windows.
TEST(MetricsJson, ReadingBackAndWritingAgainGivesTheSameDocument) {
  SyntheticLog both;
  both.estimate = true;
  both.e_true = [](double s, double) { return 3 * std::sin(s / 90); };
  both.e_est = [](double s, double) { return 2.5 * std::sin(s / 90 + 0.1); };
  both.pitch_deg = [](double t) { return 0.4 * std::sin(t); };
  SyntheticLog lost;
  lost.s_end_mm = 812;
  lost.e_true = [](double s, double) { return std::cos(s / 70); };
  for (const SyntheticLog& spec : {both, lost}) {
    const RunMetrics m = analyze(make_log(paper_track(), spec));
    const nlohmann::json j = metrics_to_json(m, {"run", "run.csv", "paper.json"});
    RunInputs inputs;
    const RunMetrics back = metrics_from_json(j, "metrics.json", &inputs);
    EXPECT_EQ(metrics_to_json(back, inputs).dump(), j.dump());
    EXPECT_EQ(back.status, m.status);
    EXPECT_EQ(back.primary.overall.rmse_mm, m.primary.overall.rmse_mm);
    EXPECT_EQ(back.other.has_value(), m.other.has_value());
    EXPECT_EQ(inputs.telemetry, "run.csv");
  }
  nlohmann::json bad = metrics_to_json(analyze(make_log(paper_track(), lost)), {"run", "run.csv", "paper.json"});
  bad["status"] = "lost";
  try {
    metrics_from_json(bad, "m.json");
    FAIL() << "an unknown status was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "m.json: /status: expected completed, track_lost or fell (got \"lost\")");
  }
  bad.erase("segments");
  bad["status"] = "fell";
  bad["by_kind"]["curve"]["rmse_mm"] = "x";
  try {
    metrics_from_json(bad, "m.json");
    FAIL() << "a string was read as a number";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "m.json: /by_kind/curve/rmse_mm: expected a number or null");
  }
  bad["by_kind"]["curve"]["rmse_mm"] = nullptr;
  bad["error_channel"] = "estimate";
  try {
    metrics_from_json(bad, "m.json");
    FAIL() << "an unknown channel was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "m.json: /error_channel: \"estimate\" is not a channel (true or estimated)");
  }
}

TEST(Limits, ReportsEveryViolationAndNulls) {
  nlohmann::json metrics = {{"status", "track_lost"},
                            {"overall", {{"rmse_mm", 3.4}}},
                            {"by_kind", {{"curve", {{"steady_state_mm", nullptr}}}}},
                            {"segments", {{{"max_abs_mm", 1.0}}}}};
  auto limits = limits_from_json(nlohmann::json::parse(R"({"limits": [
      {"path": "status", "equals": "completed"},
      {"path": "overall.rmse_mm", "max": 3},
      {"path": "/overall/rmse_mm", "min": 1},
      {"path": "by_kind.curve.steady_state_mm", "max": 2},
      {"path": "segments.0.max_abs_mm", "max": 2}]})"),
                                 "l.json");
  auto v = check_limits(metrics, limits, "l.json");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0], "status = \"track_lost\", expected \"completed\"");
  EXPECT_EQ(v[1], "overall.rmse_mm = 3.4 > max 3");
  EXPECT_EQ(v[2], "by_kind.curve.steady_state_mm = null (the run never reached it)");
  // A log without a clock: its time figures are null for that reason, its windows not.
  const nlohmann::json untimed = {{"weighting", "distance"},
                                  {"overall", {{"iae_mm_s", nullptr}}},
                                  {"by_kind", {{"curve", {{"steady_state_mm", nullptr}}}}}};
  const auto nulls = check_limits(untimed,
                                  limits_from_json(nlohmann::json::parse(R"({"limits": [
      {"path": "overall.iae_mm_s", "max": 40}, {"path": "by_kind.curve.steady_state_mm", "max": 2}]})"),
                                                   "l.json"),
                                  "l.json");
  ASSERT_EQ(nulls.size(), 2u);
  EXPECT_EQ(nulls[0],
            "overall.iae_mm_s = null (a figure of time, and the log has no clock: it is weighted by distance)");
  EXPECT_EQ(nulls[1], "by_kind.curve.steady_state_mm = null (the run never reached it)");
  auto typo =
      limits_from_json(nlohmann::json::parse(R"({"limits": [{"path": "overal.rmse_mm", "max": 3}]})"), "l.json");
  EXPECT_THROW(check_limits(metrics, typo, "l.json"), InputError);
  EXPECT_THROW(limits_from_json(nlohmann::json::parse(R"({"limits": [{"path": "a"}]})"), "l.json"), InputError);
  EXPECT_THROW(limits_from_json(nlohmann::json::parse(R"({"limits": [{"path": "a", "mx": 1}]})"), "l.json"),
               InputError);
}

TEST(CheckReport, ABaselineCatchesWorseFiguresLostWindowsAndALostCompletion) {
  const nlohmann::json base = nlohmann::json::parse(R"({"status": "completed", "distance_mm": 2742,
      "overall": {"rmse_mm": 2.0, "iae_mm_s": 20, "max_abs_mm": 9}, "pitch": {"std_deg": 0.4},
      "by_kind": {"straight": {"max_abs_mm": 0.6}, "turn90": {"max_abs_mm": 9}, "light_zone": {"max_abs_mm": 8},
                  "curve": {"steady_state_mm": 1.2}}})");
  nlohmann::json now = base;
  now["overall"]["rmse_mm"] = 2.09;                      // +4.5 %: within 5 %
  now["by_kind"]["straight"]["max_abs_mm"] = 0.5;        // better
  now["by_kind"]["curve"]["steady_state_mm"] = nullptr;  // the curve no longer reached
  now["status"] = "track_lost";
  now["distance_mm"] = 1300;  // shorter is worse
  const auto r = compare_with_baseline(now, base, 5.0, {});
  std::vector<std::string> failed;
  for (const auto& g : r) {
    if (!g.failure.empty()) failed.push_back(g.path);
  }
  EXPECT_EQ(failed, (std::vector<std::string>{"distance_mm", "by_kind.curve.steady_state_mm", "status"}));
  CheckReport report;
  report.metrics_file = "now.json";
  report.baseline_file = "main <&> \"x\".json";
  report.max_regression_pct = 5;
  report.regressions = r;
  const std::string xml = check_report_junit(report);
  EXPECT_NE(xml.find("tests=\"10\" failures=\"3\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("main &lt;&amp;&gt; &quot;x&quot;.json"), std::string::npos) << "names are escaped";
  EXPECT_EQ(report.failures(), 3u);
}

}  // namespace
}  // namespace magnav
