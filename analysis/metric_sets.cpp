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

}  // namespace

SetLayout layout_of_sets(const AlignedRun& run, const Track& track, std::size_t end) {
  SetLayout layout;
  layout.regions = track.regions.size();
  if (!track.closed) return layout;
  int lo = 1 << 30, hi = -(1 << 30);
  for (std::size_t i = 0; i < end; ++i) {
    if (run.place[i] == Placement::on_track) lo = std::min(lo, run.lap[i]), hi = std::max(hi, run.lap[i]);
  }
  if (lo <= hi) layout.first_lap = lo, layout.laps = static_cast<std::size_t>(hi - lo + 1);
  return layout;
}

void Membership::cut_at(std::size_t end) {
  while (!runs.empty() && runs.back().begin >= end) runs.pop_back();
  if (!runs.empty()) runs.back().stop = std::min(runs.back().stop, end);
}

Membership membership_of(const AlignedRun& run, std::size_t end, const SetLayout& layout, const Track& track,
                         double steady_skip_mm) {
  Membership m;
  m.list_begin.push_back(0);
  std::map<std::vector<uint32_t>, uint32_t> known;
  std::vector<uint32_t> list, previous;
  uint32_t previous_k = UINT32_MAX;  // the last list worked out
  const double L = track.length_mm;
  // Every test below is of s_lap against a region's start, its steady start or its end, so
  // between two neighbouring such points (and within one lap) the list stays the same: a
  // sample strictly inside the previous one's cell takes its list without the tests.
  std::vector<double> edges;
  for (const TrackRegion& reg : track.regions) {
    edges.insert(edges.end(), {reg.s_start_mm, reg.s_start_mm + steady_skip_mm, reg.s_end_mm});
  }
  std::sort(edges.begin(), edges.end());
  double cell_lo = 0.0, cell_hi = 0.0;  // empty: no cell yet
  int cell_lap = 0;
  const auto join = [&](std::size_t i, uint32_t k) {
    if (!m.runs.empty() && m.runs.back().stop == i && m.runs.back().list == k) {
      ++m.runs.back().stop;
    } else {
      m.runs.push_back({i, i + 1, k});
    }
  };
  for (std::size_t i = 0; i < end; ++i) {
    if (run.place[i] != Placement::on_track) continue;
    const int lap = run.lap[i];
    const double s_lap = run.s_in_lap_mm(i);
    if (previous_k != UINT32_MAX && lap == cell_lap && s_lap > cell_lo && s_lap < cell_hi) {
      join(i, previous_k);
      continue;
    }
    const auto at_or_above = std::lower_bound(edges.begin(), edges.end(), s_lap);
    const bool on_edge = at_or_above != edges.end() && *at_or_above == s_lap;
    cell_lo = on_edge ? s_lap : at_or_above == edges.begin() ? -INFINITY : *(at_or_above - 1);
    cell_hi = on_edge ? s_lap : at_or_above == edges.end() ? INFINITY : *at_or_above;
    cell_lap = lap;
    list.clear();
    const auto add = [&](std::size_t set) { list.push_back(static_cast<uint32_t>(set)); };
    add(layout.overall());
    if (track.closed) add(layout.lap(lap));
    // Kinds once each, however many regions of the kind hold the sample.
    bool kind_in[kRegionKindCount] = {};
    for (std::size_t r = 0; r < track.regions.size(); ++r) {
      const TrackRegion& reg = track.regions[r];
      const std::size_t kind = static_cast<std::size_t>(reg.kind);
      if (region_holds(reg, s_lap, L)) add(layout.region(lap, r)), kind_in[kind] = true;
      if (window_holds(s_lap, reg.s_start_mm + steady_skip_mm, reg.s_end_mm, L)) add(layout.region_steady(lap, r));
    }
    for (std::size_t kind = 0; kind < kRegionKindCount; ++kind) {
      if (kind_in[kind]) add(layout.kind(kind));
    }
    if (previous_k == UINT32_MAX || list != previous) {
      const auto [at, fresh] = known.try_emplace(list, static_cast<uint32_t>(known.size()));
      if (fresh) {
        m.entries.insert(m.entries.end(), list.begin(), list.end());
        m.list_begin.push_back(static_cast<uint32_t>(m.entries.size()));
      }
      previous_k = at->second;
      previous = list;
    }
    join(i, previous_k);
  }
  return m;
}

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

}  // namespace magnav::metric_sets
