#include "analysis/metric_sets.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>
#include <map>
#include <numeric>

#include "core/huge_pages.hpp"
#include "core/stats.hpp"

namespace magnav::metric_sets {

namespace {

// Accumulates error statistics over the samples of one set and the intervals between
// consecutive ones (the previous sample with a value, when it was in the set too).
class StatsAccumulator {
 public:
  // What a sample, or an interval between two, adds to every set that holds it: worked out
  // once however many sets that is.
  struct SampleTerms {
    double e, abs_e, sq;
  };
  struct IntervalTerms {
    double dt, abs_area, sq_area, e_area;
  };
  static SampleTerms sample_terms(double e) { return {e, std::abs(e), e * e}; }
  static IntervalTerms interval_terms(double e0, double e1, double dt) {
    return {dt, 0.5 * (abs_integrand(e0, e1)) * dt, 0.5 * (e0 * e0 + e1 * e1) * dt, 0.5 * (e0 + e1) * dt};
  }
  void add(const SampleTerms& s) {
    ++samples_;
    max_abs_ = std::max(max_abs_, s.abs_e);
    sum_e_ += s.e;
    sum_abs_ += s.abs_e;
    sum_sq_ += s.sq;
  }
  void add(const IntervalTerms& i) {
    span_ += i.dt;
    int_abs_ += i.abs_area;
    int_sq_ += i.sq_area;
    int_e_ += i.e_area;
  }
  ErrorStats result() const {
    ErrorStats s;
    s.samples = samples_;
    s.span = span_;
    s.abs_integral = int_abs_;
    if (samples_ == 0) return s;
    const double n = static_cast<double>(samples_);
    s.max_abs_mm = max_abs_;
    if (span_ > 0.0) {
      s.rmse_mm = std::sqrt(int_sq_ / span_);
      s.mean_abs_mm = int_abs_ / span_;
      s.mean_signed_mm = int_e_ / span_;
    } else {  // a single instant: sample averages
      s.rmse_mm = std::sqrt(sum_sq_ / n);
      s.mean_abs_mm = sum_abs_ / n;
      s.mean_signed_mm = sum_e_ / n;
    }
    s.sample_mean_abs_mm = sum_abs_ / n;
    return s;
  }
  double sample_mean() const { return samples_ ? sum_e_ / static_cast<double>(samples_) : 0.0; }

 private:
  // ∫|e| over a linear piece: where it changes sign, |e| is two triangles.
  static double abs_integrand(double e0, double e1) {
    if ((e0 >= 0) == (e1 >= 0)) return std::abs(e0) + std::abs(e1);
    return (e0 * e0 + e1 * e1) / (std::abs(e0) + std::abs(e1));
  }
  std::size_t samples_ = 0;
  double max_abs_ = 0.0, sum_e_ = 0.0, sum_abs_ = 0.0, sum_sq_ = 0.0;
  double span_ = 0.0, int_abs_ = 0.0, int_sq_ = 0.0, int_e_ = 0.0;
};

// The largest excursion's shape (ErrorStats::peak_at_mm and after), fed in sample order.
// A larger |e| starts a new excursion; every later sample is compared with the final peak.
// A set of several pieces (a kind's regions) is broken between them: what follows a peak
// counts only within the peak's own piece.
class PeakTracker {
 public:
  static constexpr double kSettledShare = 0.25;  // "died away": below a quarter of the peak
  void break_here() { ++piece_; }
  void add(double e, double s_mm) {
    const double a = std::abs(e);
    if (!seen_ || a > peak_abs_) {
      seen_ = true;
      peak_abs_ = a;
      peak_sign_ = e < 0.0 ? -1.0 : 1.0;
      peak_s_ = last_above_s_ = s_mm;
      peak_piece_ = piece_;
      rebound_ = 0.0;
      ends_above_ = true;
      return;
    }
    if (piece_ != peak_piece_) return;
    rebound_ = std::max(rebound_, -peak_sign_ * e);
    ends_above_ = a > kSettledShare * peak_abs_;
    if (ends_above_) last_above_s_ = s_mm;
  }
  // An excursion still above a quarter of its peak at its piece's last sample runs past the
  // set: how far it took to die away, and how far it swung back after, are not in the set
  // (null), never the set's own length or a swing of 0.
  void write(ErrorStats& st) const {
    if (!seen_) return;
    st.peak_at_mm = peak_s_;
    if (ends_above_) return;
    st.rebound_mm = rebound_;
    st.settle_mm = last_above_s_ - peak_s_;
  }

 private:
  bool seen_ = false;
  std::size_t piece_ = 0, peak_piece_ = 0;
  double peak_abs_ = 0.0, peak_sign_ = 1.0, peak_s_ = 0.0, last_above_s_ = 0.0, rebound_ = 0.0;
  bool ends_above_ = false;  // the peak's piece's latest sample is above the settled share
};

// The runs of samples with values on channel e, [begin, stop): a membership run from its
// first sample with a value (a run without one is left out).
using Stretch = Membership::Run;
std::vector<Stretch> value_stretches(const Column<double>& e, const Membership& member) {
  std::vector<Stretch> stretches;
  for (Stretch r : member.runs) {
    while (r.begin < r.stop && !std::isfinite(e[r.begin])) ++r.begin;
    if (r.begin < r.stop) stretches.push_back(r);
  }
  return stretches;
}

// Which sets hold the very same samples: a set's stretches (in order) say which samples
// it has, so two with the same list are one set twice. `same_as[j]` is the first set with
// j's stretches (j itself for the first); a set in no stretch has no samples.
struct SetStretches {
  std::vector<std::vector<uint32_t>> of;  // per set: the stretches that hold it, in order
  std::vector<std::size_t> same_as;
};
SetStretches set_stretches(const std::vector<Stretch>& stretches, const Membership& member, std::size_t set_count) {
  SetStretches s;
  s.of.resize(set_count);
  for (std::size_t k = 0; k < stretches.size(); ++k) {
    for (const uint32_t j : member.sets(stretches[k].list)) s.of[j].push_back(static_cast<uint32_t>(k));
  }
  s.same_as.resize(set_count);
  std::map<std::vector<uint32_t>, std::size_t> first_with;
  for (std::size_t j = 0; j < set_count; ++j) {
    s.same_as[j] = s.of[j].empty() ? j : first_with.try_emplace(s.of[j], j).first->second;
  }
  return s;
}

// The sums of every distinct set whose share is `share`. A sample's terms (and its
// interval's, to the sample before it with a value) are worked out once and added to each
// such set of its stretch, the sets' sums independent of one another (so they overlap in
// the processor) and each in sample order. An interval joins a sample to the one before it
// when both are in the set: within a stretch always, at its start when the previous
// stretch had the set. `last`: per set, the ordinal (among samples with a value) of its
// last sample so far.
std::vector<StatsAccumulator> accumulate_sets(const Column<double>& e, const Column<double>& axis,
                                              const std::vector<Stretch>& stretches, const Membership& member,
                                              const SetStretches& same, const std::vector<int>& share_of, int share) {
  const std::size_t set_count = share_of.size();
  std::vector<StatsAccumulator> acc(set_count);
  std::vector<std::size_t> last(set_count, SIZE_MAX);
  double e_prev = 0.0, at_prev = 0.0;  // the last value and where it was on the weighting axis
  std::size_t ordinal = 0;
  std::vector<uint32_t> sets;
  for (const Stretch& stretch : stretches) {
    sets.clear();
    for (const uint32_t j : member.sets(stretch.list)) {
      if (same.same_as[j] == j && share_of[j] == share) sets.push_back(j);
    }
    // A set joins the stretch's first value to the one before it only where it held that
    // one too; past the first value every set of the stretch does.
    const std::size_t first_values = ordinal;
    for (std::size_t i = stretch.begin; i < stretch.stop; ++i) {
      if (!std::isfinite(e[i])) continue;
      const auto sample = StatsAccumulator::sample_terms(e[i]);
      const bool first = ordinal == first_values;
      if (ordinal > 0) {
        const auto interval = StatsAccumulator::interval_terms(e_prev, e[i], axis[i] - at_prev);
        for (const uint32_t j : sets) {
          if (!first || last[j] == ordinal - 1) acc[j].add(interval);
        }
      }
      for (const uint32_t j : sets) acc[j].add(sample);
      ++ordinal;
      e_prev = e[i];
      at_prev = axis[i];
    }
    for (const uint32_t j : sets) last[j] = ordinal - 1;
  }
  return acc;
}

// Every distinct set's sums, shared out over `threads` by the samples each adds to (a
// stretch's length for each set it holds), the largest set to the lighter share first;
// each thread with its own sums (neighbouring sets' sums on one cache line would be
// written by both).
std::vector<StatsAccumulator> sums_of_sets(const Column<double>& e, const Column<double>& axis,
                                           const std::vector<Stretch>& stretches, const Membership& member,
                                           const SetStretches& same, int threads) {
  const std::size_t set_count = same.same_as.size();
  std::vector<int> share_of(set_count, 0);
  if (threads > 1) {
    std::vector<std::size_t> work(set_count, 0), order;
    for (std::size_t j = 0; j < set_count; ++j) {
      if (same.same_as[j] != j) continue;
      for (const uint32_t k : same.of[j]) work[j] += stretches[k].stop - stretches[k].begin;
      order.push_back(j);
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return work[a] > work[b]; });
    std::size_t load[2] = {0, 0};
    for (const std::size_t j : order) {
      share_of[j] = load[1] < load[0] ? 1 : 0;
      load[share_of[j]] += work[j];
    }
  }
  const auto sums = [&](int share) { return accumulate_sets(e, axis, stretches, member, same, share_of, share); };
  if (threads < 2) return sums(0);
  std::future<std::vector<StatsAccumulator>> other = start_beside(Parallelism{threads}, [&] { return sums(1); });
  std::vector<StatsAccumulator> acc = sums(0);
  const std::vector<StatsAccumulator> acc_other = other.get();
  for (std::size_t j = 0; j < set_count; ++j) {
    if (share_of[j] == 1) acc[j] = acc_other[j];
  }
  return acc;
}

// A set's order statistics, added to its sums' figures: the spread about the mean, the
// median of |e| and the largest excursion's shape, read in sample order from its stretches
// where the samples lie (no copy of them: the selector keeps counts and one bin's values).
void add_order_statistics(ErrorStats& st, const AlignedRun& run, const Column<double>& e,
                          const std::vector<Stretch>& stretches, const std::vector<uint32_t>& mine, double mean,
                          MagnitudeSelector& selector) {
  PeakTracker peak;
  double sq = 0.0;
  selector.start(st.samples);
  std::size_t previous_stop = SIZE_MAX;
  for (const uint32_t k : mine) {
    const Stretch& r = stretches[k];
    if (previous_stop != SIZE_MAX && r.begin != previous_stop) peak.break_here();
    previous_stop = r.stop;
    for (std::size_t i = r.begin; i < r.stop; ++i) {
      const double v = e[i];
      if (!std::isfinite(v)) continue;
      peak.add(v, run.s_in_lap_mm(i));
      sq += (v - mean) * (v - mean);
      selector.count(std::abs(v));
    }
  }
  peak.write(st);
  st.std_mm = std::sqrt(sq / static_cast<double>(st.samples));
  st.median_abs_mm = selector.kth_smallest(st.samples / 2, [&](auto&& visit) {
    for (const uint32_t k : mine) {
      for (std::size_t i = stretches[k].begin; i < stretches[k].stop; ++i) {
        if (std::isfinite(e[i])) visit(std::abs(e[i]));
      }
    }
  });
}

// Sample i is scored on channel e: on the track, with a value.
bool scored_on(const AlignedRun& run, const Column<double>& e, std::size_t i) {
  return run.place[i] == Placement::on_track && std::isfinite(e[i]);
}

// A lap's ends on one channel: where the run crossed its start line going in and out (the
// time there interpolated between the scored samples on either side of the line; without
// a crossing, the first or last scored sample's), and whether it was driven from one
// crossing to the next. A run that starts (or ends) within the completion tolerance of the
// line counts as crossing it there: whatever the spacing of the samples, a lap is judged by
// the line, not by a sample that happens to lie near it.
struct LapSpan {
  double t0 = NAN, t1 = NAN;  // s
  bool scored = false, entered = false, left = false;
};

// Each lap's ends on channel e over the samples [0, end) (indexed as layout.lap(n) - 1).
std::vector<LapSpan> lap_spans(const AlignedRun& run, const Column<double>& e, std::size_t end, const SetLayout& layout,
                               double lap_length_mm, double tolerance_mm) {
  std::vector<LapSpan> laps(layout.laps);
  const auto span_of = [&](int lap) -> LapSpan& { return laps[layout.lap(lap) - 1]; };
  std::size_t prev = end;  // the last scored sample so far
  for (std::size_t i = 0; i < end; ++i) {
    if (!scored_on(run, e, i)) continue;
    LapSpan& lap = span_of(run.lap[i]);
    if (prev == end) {
      lap.entered = run.s_in_lap_mm(i) <= tolerance_mm;
    } else if (run.lap[i] == run.lap[prev] + 1) {
      // Over the start line, forward: the time at s = the line, between the two samples.
      const double line = run.lap[i] * lap_length_mm, ds = run.s_mm[i] - run.s_mm[prev];
      const double f = ds > 0.0 ? (line - run.s_mm[prev]) / ds : 0.0;
      const double t_line = run.t_s[prev] + f * (run.t_s[i] - run.t_s[prev]);
      LapSpan& before = span_of(run.lap[prev]);
      before.t1 = t_line;
      before.left = true;
      lap.t0 = t_line;
      lap.entered = true;
    }
    if (!lap.scored) {
      if (std::isnan(lap.t0)) lap.t0 = run.t_s[i];
      lap.scored = true;
    }
    if (!lap.left) lap.t1 = run.t_s[i];
    prev = i;
  }
  if (prev != end && run.s_in_lap_mm(prev) >= lap_length_mm - tolerance_mm) span_of(run.lap[prev]).left = true;
  return laps;
}

std::optional<double> abs_mean(const ErrorStats& s) {
  if (!s.mean_signed_mm) return std::nullopt;
  return std::abs(*s.mean_signed_mm);
}

// The kind's steady state over several curves (and laps): each curve's own |mean signed
// error|, then their mean weighted by the span each was measured over. A pooled mean would
// let a left-hand curve's offset to the outside cancel a right-hand one's (a figure-eight
// reads 0); where every curve's offset has one sign this equals the pooled mean, so a track
// of one curve, or of curves all one way, reads as before.
std::optional<double> steady_state_over_curves(const std::vector<SegmentMetrics>& segments,
                                               const std::vector<double>& steady_spans) {
  double weighted = 0.0, span = 0.0, plain = 0.0;
  std::size_t n = 0;
  std::optional<double> only;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (segments[i].kind != RegionKind::curve || !segments[i].steady_state_mm) continue;
    weighted += *segments[i].steady_state_mm * steady_spans[i];
    span += steady_spans[i];
    plain += *segments[i].steady_state_mm;
    only = segments[i].steady_state_mm;
    ++n;
  }
  if (n <= 1) return only;  // one curve's own figure, not its weighted mean of one (the same to rounding)
  return span > 0.0 ? weighted / span : plain / static_cast<double>(n);  // spans of one sample each: unweighted
}

// One channel's metrics from its sets' figures (indexed as `layout`) and its laps' ends:
// the whole run's, each region's in each lap, each lap's and each kind's.
ChannelMetrics channel_from_sets(Channel name, const std::vector<ErrorStats>& stats, const SetLayout& layout,
                                 const std::vector<LapSpan>& spans, const Track& track, double max_s) {
  const double L = track.length_mm;
  ChannelMetrics m;
  m.channel = name;
  m.overall = stats[layout.overall()];
  std::vector<double> steady_spans;  // by segment
  for (std::size_t l = 0; l < (track.closed ? layout.laps : 1); ++l) {
    const int lap_number = layout.first_lap + static_cast<int>(l);
    for (std::size_t r = 0; r < track.regions.size(); ++r) {
      const TrackRegion& reg = track.regions[r];
      SegmentMetrics seg;
      seg.name = reg.name;
      seg.kind = reg.kind;
      seg.shape = reg.shape;
      seg.lap = track.closed ? lap_number : -1;
      seg.s_start_mm = reg.s_start_mm;
      seg.s_end_mm = reg.s_end_mm;
      seg.stats = stats[layout.region(lap_number, r)];
      seg.completed = max_s >= (track.closed ? lap_number * L : 0.0) + reg.s_end_mm;
      if (reg.kind == RegionKind::curve) seg.steady_state_mm = abs_mean(stats[layout.region_steady(lap_number, r)]);
      m.segments.push_back(seg);
      steady_spans.push_back(stats[layout.region_steady(lap_number, r)].span);
    }
    if (track.closed && spans[l].scored) {
      LapMetrics lap;
      lap.lap = lap_number;
      lap.t_start_s = spans[l].t0;
      lap.t_end_s = spans[l].t1;
      lap.complete = spans[l].entered && spans[l].left;
      lap.stats = stats[layout.lap(lap_number)];
      m.laps.push_back(lap);
    }
  }
  for (RegionKind kind : kRegionKinds) {
    KindMetrics& km = m.kind(kind);
    km.stats = stats[layout.kind(static_cast<std::size_t>(kind))];
    if (kind == RegionKind::curve) km.steady_state_mm = steady_state_over_curves(m.segments, steady_spans);
  }
  return m;
}

}  // namespace

std::vector<ErrorStats> set_figures(const AlignedRun& run, const Column<double>& e, const Membership& member,
                                    const SetLayout& layout, int threads) {
  const std::size_t set_count = layout.count();
  const std::vector<Stretch> stretches = value_stretches(e, member);
  const SetStretches same = set_stretches(stretches, member, set_count);
  const std::vector<StatsAccumulator> acc = sums_of_sets(e, run.weight_axis(), stretches, member, same, threads);
  std::vector<ErrorStats> figures(set_count);
  // Order statistics for each distinct set that holds samples and that some set not steady
  // stands for, the largest first (threads that take the next one then end together).
  std::vector<char> wanted(set_count, 0);
  for (std::size_t j = 0; j < set_count; ++j) {
    figures[j] = acc[same.same_as[j]].result();
    if (!layout.is_steady(j) && figures[j].samples > 0) wanted[same.same_as[j]] = 1;
  }
  std::vector<std::size_t> order;
  for (std::size_t j = 0; j < set_count; ++j) {
    if (wanted[j]) order.push_back(j);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return figures[a].samples > figures[b].samples; });
  std::atomic<std::size_t> next{0};
  const auto take_sets = [&] {
    MagnitudeSelector selector;
    for (std::size_t k; (k = next.fetch_add(1)) < order.size();) {
      const std::size_t j = order[k];
      add_order_statistics(figures[j], run, e, stretches, same.of[j], acc[j].sample_mean(), selector);
    }
  };
  std::future<void> helper;
  if (threads > 1 && order.size() > 1) helper = start_beside(Parallelism{threads}, take_sets);
  take_sets();
  if (helper.valid()) helper.get();
  for (std::size_t j = 0; j < set_count; ++j) {
    if (same.same_as[j] != j && wanted[same.same_as[j]]) figures[j] = figures[same.same_as[j]];
  }
  return figures;
}

ChannelMetrics channel_metrics(const AlignedRun& run, const Column<double>& e, Channel name, std::size_t end,
                               double max_s_mm, const Membership& member, const SetLayout& layout, const Track& track,
                               double completion_tolerance_mm, int threads) {
  const std::vector<LapSpan> spans = track.closed
                                         ? lap_spans(run, e, end, layout, track.length_mm, completion_tolerance_mm)
                                         : std::vector<LapSpan>(layout.laps);
  return channel_from_sets(name, set_figures(run, e, member, layout, threads), layout, spans, track, max_s_mm);
}

}  // namespace magnav::metric_sets
