// The sets' figures (analysis/metric_sets) against each set's samples gathered here one by
// one, by the plain rule of what a set holds: on random loops and open lines with
// overlapping regions, robots that back up and leave the line, and gaps in the error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "analysis/metric_sets.hpp"
#include "analysis/metrics.hpp"

namespace magnav {
namespace {

using metric_sets::SetLayout;

// A track of `regions` random regions in a row over [0, L], each of a random kind, and one
// light zone across two of them: only what the sets read (length, loop, regions).
Track random_regions_track(std::mt19937& rng, bool closed) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Track t;
  t.closed = closed;
  t.length_mm = 2000.0 + 2000.0 * u(rng);
  const RegionKind kinds[] = {RegionKind::straight, RegionKind::turn90, RegionKind::curve};
  double s = 0.0;
  while (s < t.length_mm) {
    const double end = std::min(t.length_mm, s + 150.0 + 500.0 * u(rng));
    t.regions.push_back({"r" + std::to_string(t.regions.size()), kinds[rng() % 3], s, end, {}});
    s = end;
  }
  const double zone = t.length_mm * u(rng) * 0.7;
  t.regions.push_back({"zone", RegionKind::light_zone, zone, zone + 0.25 * t.length_mm, {}});
  return t;
}

// A robot's samples along it: steps of -1..3 mm (backing up now and then), several laps on a
// loop; some samples off the line, some without an error value.
AlignedRun random_run(std::mt19937& rng, const Track& track, std::size_t n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 2.0);
  AlignedRun run;
  run.closed = track.closed;
  run.lap_length_mm = track.length_mm;
  double s = 1.0, t = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s = std::clamp(s + (u(rng) < 0.1 ? -1.0 : 3.0) * u(rng), 0.0, track.closed ? INFINITY : track.length_mm);
    t += 0.002 + 0.01 * u(rng);
    const bool off = u(rng) < 0.03;
    run.t_s.push_back(t);
    run.place.push_back(off ? Placement::off_line : Placement::on_track);
    run.s_mm.push_back(s);
    run.lap.push_back(track.closed ? static_cast<int>(std::floor(s / track.length_mm)) : 0);
    run.e_mm.push_back(off || u(rng) < 0.02 ? NAN : normal(rng));
  }
  return run;
}

SetLayout layout_of(const AlignedRun& run, const Track& track) {
  SetLayout layout;
  layout.regions = track.regions.size();
  if (track.closed) {
    const auto [lo, hi] = std::minmax_element(run.lap.begin(), run.lap.end());
    layout.first_lap = *lo;
    layout.laps = static_cast<std::size_t>(*hi - *lo + 1);
  }
  return layout;
}

// Whether sample i is in set j, by the sets' definitions.
bool in_set(const AlignedRun& run, const Track& track, const SetLayout& layout, double skip, std::size_t i,
            std::size_t j) {
  const double s = run.s_in_lap_mm(i), L = track.length_mm;
  if (j == layout.overall()) return true;
  const auto kind_holds = [&](std::size_t k) {
    return std::any_of(track.regions.begin(), track.regions.end(), [&](const TrackRegion& r) {
      return static_cast<std::size_t>(r.kind) == k && window_holds(s, r.s_start_mm, r.s_end_mm, L);
    });
  };
  for (std::size_t k = 0; k < kRegionKindCount; ++k) {
    if (j == layout.kind(k)) return kind_holds(k);
  }
  for (std::size_t l = 0; l < layout.laps; ++l) {
    const int lap = layout.first_lap + static_cast<int>(l);
    if (j == layout.lap(lap)) return track.closed && run.lap[i] == lap;  // an open track has no lap sets
    for (std::size_t r = 0; r < track.regions.size(); ++r) {
      const TrackRegion& reg = track.regions[r];
      if (j == layout.region(lap, r)) return run.lap[i] == lap && region_holds(reg, s, L);
      if (j == layout.region_steady(lap, r))
        return run.lap[i] == lap && window_holds(s, reg.s_start_mm + skip, reg.s_end_mm, L);
    }
  }
  ADD_FAILURE() << "set " << j << " is in no part of the layout";
  return false;
}

TEST(MetricSets, EverySetsFiguresAreThoseOfItsSamplesGatheredOneByOne) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    const bool closed = trial % 2 == 0;
    const Track track = random_regions_track(rng, closed);
    const AlignedRun run = random_run(rng, track, closed ? 9000 : 3000);
    const double skip = 30.0 + 50.0 * (trial % 3);
    const SetLayout layout = layout_of(run, track);
    const metric_sets::Membership member = metric_sets::membership_of(run, run.t_s.size(), layout, track, skip);
    const std::vector<ErrorStats> one = metric_sets::set_figures(run, run.e_mm, member, layout, 1);
    const std::vector<ErrorStats> two = metric_sets::set_figures(run, run.e_mm, member, layout, 2);
    ASSERT_EQ(one.size(), layout.count());
    ASSERT_EQ(two.size(), layout.count());
    const std::string what = "trial " + std::to_string(trial) + (closed ? " (loop)" : " (open)");
    for (std::size_t j = 0; j < layout.count(); ++j) {
      const std::string where = what + ", set " + std::to_string(j);
      // The samples with a value, in order, and the intervals to the one before (when in the set).
      std::vector<double> abs_e;
      double sq_area = 0.0, span = 0.0, sum = 0.0;
      std::size_t previous = SIZE_MAX;
      bool previous_in = false;
      for (std::size_t i = 0; i < run.t_s.size(); ++i) {
        if (run.place[i] != Placement::on_track || !std::isfinite(run.e_mm[i])) continue;
        const bool in = in_set(run, track, layout, skip, i, j);
        if (in) abs_e.push_back(std::abs(run.e_mm[i])), sum += run.e_mm[i];
        if (in && previous_in) {
          const double dt = run.t_s[i] - run.t_s[previous];
          sq_area += 0.5 * (run.e_mm[i] * run.e_mm[i] + run.e_mm[previous] * run.e_mm[previous]) * dt;
          span += dt;
        }
        previous = i, previous_in = in;
      }
      const ErrorStats& got = one[j];
      ASSERT_EQ(got.samples, abs_e.size()) << where;
      // Two threads: the same figures to the bit.
      EXPECT_EQ(two[j].samples, got.samples) << where;
      EXPECT_EQ(two[j].rmse_mm, got.rmse_mm) << where;
      EXPECT_EQ(two[j].mean_abs_mm, got.mean_abs_mm) << where;
      EXPECT_EQ(two[j].median_abs_mm, got.median_abs_mm) << where;
      EXPECT_EQ(two[j].std_mm, got.std_mm) << where;
      EXPECT_EQ(two[j].peak_at_mm, got.peak_at_mm) << where;
      if (abs_e.empty()) continue;
      EXPECT_EQ(*got.max_abs_mm, *std::max_element(abs_e.begin(), abs_e.end())) << where;
      EXPECT_NEAR(got.span, span, 1e-9 * span) << where;
      if (span > 0.0) {
        EXPECT_NEAR(*got.rmse_mm, std::sqrt(sq_area / span), 1e-9) << where;
      }
      if (layout.is_steady(j)) continue;  // sums only: nothing reports a steady set's order statistics
      const double mean = sum / static_cast<double>(abs_e.size());
      double sq = 0.0;
      for (std::size_t i = 0; i < run.t_s.size(); ++i) {
        if (run.place[i] == Placement::on_track && std::isfinite(run.e_mm[i]) &&
            in_set(run, track, layout, skip, i, j)) {
          sq += (run.e_mm[i] - mean) * (run.e_mm[i] - mean);
        }
      }
      ASSERT_TRUE(got.std_mm && got.median_abs_mm) << where;
      EXPECT_NEAR(*got.std_mm, std::sqrt(sq / static_cast<double>(abs_e.size())), 1e-9) << where;
      std::vector<double> sorted = abs_e;
      std::sort(sorted.begin(), sorted.end());
      EXPECT_EQ(*got.median_abs_mm, sorted[sorted.size() / 2]) << where;
    }
  }
}

// Every figure of two ErrorStats, to the bit.
void expect_same_stats(const ErrorStats& a, const ErrorStats& b, const std::string& where) {
  EXPECT_EQ(a.samples, b.samples) << where;
  EXPECT_EQ(a.span, b.span) << where;
  EXPECT_EQ(a.abs_integral, b.abs_integral) << where;
  for (const auto f :
       {&ErrorStats::max_abs_mm, &ErrorStats::rmse_mm, &ErrorStats::mean_abs_mm, &ErrorStats::mean_signed_mm,
        &ErrorStats::median_abs_mm, &ErrorStats::std_mm, &ErrorStats::sample_mean_abs_mm, &ErrorStats::peak_at_mm,
        &ErrorStats::rebound_mm, &ErrorStats::settle_mm}) {
    EXPECT_EQ(a.*f, b.*f) << where;
  }
}

// A log long enough for its metrics to use both cores (its sets' figures shared out) gives
// the figures, to the bit, of its first rows alone, too few for a second core: on a loop
// driven for dozens of laps whose line is lost part-way: for good; found again laps later;
// or lost by an error beyond reach, the robot on the line in the same lap after the end.
TEST(MetricSets, ALongLogGivesTheFiguresOfItsFirstRowsOnOneCore) {
  std::mt19937 rng(21);
  enum class Loss { for_good, found_again, beyond_reach };
  for (const Loss loss : {Loss::for_good, Loss::found_again, Loss::beyond_reach}) {
    const Track track = random_regions_track(rng, true);
    const bool late = loss == Loss::beyond_reach;
    // The loss lasts ~1 s (0.5 ends the run) of the first rows kept, fewer than 100,000.
    const std::size_t n = late ? 100100 : 150000, lost_from = late ? 99850 : 80000, kept = late ? 99990 : 95000;
    AlignedRun whole = random_run(rng, track, n);
    for (std::size_t i = lost_from; i < n; ++i) {
      if (loss == Loss::found_again && i >= 140000) break;
      if (late)
        whole.place[i] = Placement::on_track, whole.e_mm[i] = 50.0;  // past the 40 mm reach
      else
        whole.place[i] = Placement::off_line, whole.e_mm[i] = NAN;
    }
    const bool same_laps =
        metric_sets::layout_of_sets(whole, track, n) == metric_sets::layout_of_sets(whole, track, lost_from);
    ASSERT_EQ(same_laps, loss != Loss::found_again) << "the case this is meant to be";
    AlignedRun first = whole;
    for (auto* c : {&first.t_s, &first.s_mm, &first.e_mm}) c->resize(kept);
    first.place.resize(kept), first.lap.resize(kept);
    const RunMetrics a = compute_run_metrics(whole, track, {}), b = compute_run_metrics(first, track, {});
    const std::string what = loss == Loss::for_good      ? "lost for good"
                             : loss == Loss::found_again ? "found again"
                                                         : "beyond reach";
    ASSERT_EQ(a.status, RunStatus::track_lost) << what << ": " << a.status_reason;
    EXPECT_EQ(a.status_reason, b.status_reason) << what;
    EXPECT_EQ(a.samples_scored, b.samples_scored) << what;
    EXPECT_LT(a.samples_scored, lost_from) << what << ": scored to the loss, not past it";
    expect_same_stats(a.primary.overall, b.primary.overall, what + ", overall");
    ASSERT_EQ(a.primary.segments.size(), b.primary.segments.size()) << what;
    ASSERT_GT(a.primary.laps.size(), 20u) << what;
    for (std::size_t k = 0; k < a.primary.segments.size(); ++k) {
      const SegmentMetrics &x = a.primary.segments[k], &y = b.primary.segments[k];
      expect_same_stats(x.stats, y.stats, what + ", " + x.name + " lap " + std::to_string(x.lap));
      EXPECT_EQ(x.steady_state_mm, y.steady_state_mm) << what << ", " << x.name;
    }
    ASSERT_EQ(a.primary.laps.size(), b.primary.laps.size()) << what;
    for (std::size_t l = 0; l < a.primary.laps.size(); ++l) {
      expect_same_stats(a.primary.laps[l].stats, b.primary.laps[l].stats, what + ", lap " + std::to_string(l));
    }
    for (const RegionKind kind : kRegionKinds) {
      expect_same_stats(a.primary.kind(kind).stats, b.primary.kind(kind).stats, what + ", a kind");
    }
  }
}

}  // namespace
}  // namespace magnav
