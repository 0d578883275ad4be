#include "analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <future>
#include <map>
#include <span>

#include "core/format.hpp"
#include "core/huge_pages.hpp"
#include "core/stats.hpp"

namespace magnav {

template <class M>
auto& select_kind(M& m, RegionKind kind) {
  switch (kind) {
    case RegionKind::straight: return m.straight;
    case RegionKind::turn90: return m.turn90;
    case RegionKind::light_zone: return m.light_zone;
    case RegionKind::curve: return m.curve;
    case RegionKind::junction: return m.junction;
    case RegionKind::branch: return m.branch;
    case RegionKind::corner: return m.corner;
  }
  return m.straight;
}

const KindMetrics& kind_metrics(const ChannelMetrics& m, RegionKind kind) { return select_kind(m, kind); }

bool kind_is_optional(RegionKind k) {
  return k == RegionKind::junction || k == RegionKind::branch || k == RegionKind::corner;
}

bool kind_reported(const ChannelMetrics& m, RegionKind k) {
  return !kind_is_optional(k) || std::any_of(m.segments.begin(), m.segments.end(), [k](const SegmentMetrics& s) { return s.kind == k; });
}
KindMetrics& kind_metrics(ChannelMetrics& m, RegionKind kind) { return select_kind(m, kind); }

std::optional<RunMetrics> metrics_on_channel(const RunMetrics& m, Channel channel) {
  if (m.primary.channel == channel) return m;
  if (!m.other || m.other->channel != channel) return std::nullopt;
  RunMetrics swapped = m;
  std::swap(swapped.primary, *swapped.other);
  return swapped;
}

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
  std::size_t samples() const { return samples_; }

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
      return;
    }
    if (piece_ != peak_piece_) return;
    rebound_ = std::max(rebound_, -peak_sign_ * e);
    if (a > kSettledShare * peak_abs_) last_above_s_ = s_mm;
  }
  void write(ErrorStats& st) const {
    if (!seen_) return;
    st.peak_at_mm = peak_s_;
    st.rebound_mm = rebound_;
    st.settle_mm = last_above_s_ - peak_s_;
  }

 private:
  bool seen_ = false;
  std::size_t piece_ = 0, peak_piece_ = 0;
  double peak_abs_ = 0.0, peak_sign_ = 1.0, peak_s_ = 0.0, last_above_s_ = 0.0, rebound_ = 0.0;
};

std::optional<double> abs_mean(const ErrorStats& s) {
  if (!s.mean_signed_mm) return std::nullopt;
  return std::abs(*s.mean_signed_mm);
}


// Which sets a sample belongs to. Sets: the whole run; each lap; each (lap, region), whole
// and from steady_skip_mm in; each kind, likewise.
struct SetLayout {
  std::size_t regions = 0, laps = 1;
  int first_lap = 0;
  std::size_t overall() const { return 0; }
  std::size_t lap(int lap_number) const { return 1 + static_cast<std::size_t>(lap_number - first_lap); }
  std::size_t region(int lap_number, std::size_t r) const { return 1 + laps + static_cast<std::size_t>(lap_number - first_lap) * regions + r; }
  std::size_t region_steady(int lap_number, std::size_t r) const { return region(lap_number, r) + laps * regions; }
  std::size_t kind(std::size_t kind_index) const { return 1 + laps + 2 * laps * regions + kind_index; }
  std::size_t kind_steady(std::size_t kind_index) const { return kind(kind_index) + kRegionKindCount; }
  std::size_t count() const { return kind_steady(0) + kRegionKindCount; }
};

// The sets of each scored sample, worked out once for both channels. Neighbouring samples
// share their sets until one crosses a region's edge or the start line, so a log has a few
// hundred distinct lists however long it is: each sample holds the number of its list
// (4 bytes, not 4 per set), and `sets(i)` reads it.
struct Membership {
  static constexpr uint32_t kNone = UINT32_MAX;  // a sample in no set (not on the track)
  std::vector<uint32_t> list_of;                 // per sample i < end
  std::vector<uint32_t> list_begin;              // list k: entries [list_begin[k], list_begin[k + 1])
  std::vector<uint32_t> entries;
  std::span<const uint32_t> sets(std::size_t i) const {
    const uint32_t list = list_of[i];
    if (list == kNone) return {};
    return {entries.data() + list_begin[list], entries.data() + list_begin[list + 1]};
  }
};

Membership membership_of(const AlignedRun& run, std::size_t end, const SetLayout& layout, const Track& track,
                         const MetricsOptions& opt) {
  Membership m;
  reserve_with_huge_pages(m.list_of, end);
  m.list_begin.push_back(0);
  std::map<std::vector<uint32_t>, uint32_t> known;
  std::vector<uint32_t> list, previous;
  uint32_t previous_k = Membership::kNone;
  const double L = track.length_mm;
  // Every test below is of s_lap against a region's start, its steady start or its end, so
  // between two neighbouring such points (and within one lap) the list stays the same: a
  // sample strictly inside the previous one's cell takes its list without the tests.
  std::vector<double> edges;
  for (const TrackRegion& reg : track.regions) {
    edges.insert(edges.end(), {reg.s_start_mm, reg.s_start_mm + opt.steady_skip_mm, reg.s_end_mm});
  }
  std::sort(edges.begin(), edges.end());
  double cell_lo = 0.0, cell_hi = 0.0;  // empty: no cell yet
  int cell_lap = 0;
  for (std::size_t i = 0; i < end; ++i) {
    if (run.place[i] != Placement::on_track) {
      m.list_of.push_back(Membership::kNone);
      continue;
    }
    const int lap = run.lap[i];
    const double s_lap = run.s_in_lap_mm(i);
    if (previous_k != Membership::kNone && lap == cell_lap && s_lap > cell_lo && s_lap < cell_hi) {
      m.list_of.push_back(previous_k);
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
    bool kind_in[kRegionKindCount] = {}, kind_steady[kRegionKindCount] = {};
    for (std::size_t r = 0; r < track.regions.size(); ++r) {
      const TrackRegion& reg = track.regions[r];
      const std::size_t kind = static_cast<std::size_t>(reg.kind);
      if (region_holds(reg, s_lap, L)) add(layout.region(lap, r)), kind_in[kind] = true;
      if (window_holds(s_lap, reg.s_start_mm + opt.steady_skip_mm, reg.s_end_mm, L)) {
        add(layout.region_steady(lap, r)), kind_steady[kind] = true;
      }
    }
    for (std::size_t kind = 0; kind < kRegionKindCount; ++kind) {
      if (kind_in[kind]) add(layout.kind(kind));
      if (kind_steady[kind]) add(layout.kind_steady(kind));
    }
    if (previous_k == Membership::kNone || list != previous) {
      const auto [at, fresh] = known.try_emplace(list, static_cast<uint32_t>(known.size()));
      if (fresh) {
        m.entries.insert(m.entries.end(), list.begin(), list.end());
        m.list_begin.push_back(static_cast<uint32_t>(m.entries.size()));
      }
      previous_k = at->second;
      previous = list;
    }
    m.list_of.push_back(previous_k);
  }
  return m;
}

// Sample i is scored on channel e: on the track, with a value.
bool scored_on(const AlignedRun& run, const std::vector<double>& e, std::size_t i) {
  return run.place[i] == Placement::on_track && std::isfinite(e[i]);
}

// Each lap's first and last scored sample's time and its least and greatest s in the lap.
struct LapSpan {
  double t0 = NAN, t1 = NAN, s0 = INFINITY, s1 = -INFINITY;
};
std::vector<LapSpan> lap_spans(const AlignedRun& run, const std::vector<double>& e, std::size_t end, const SetLayout& layout) {
  std::vector<LapSpan> laps(layout.laps);
  for (std::size_t i = 0; i < end; ++i) {
    if (!scored_on(run, e, i)) continue;
    LapSpan& lap = laps[layout.lap(run.lap[i]) - 1];
    const double s_lap = run.s_in_lap_mm(i);
    if (std::isnan(lap.t0)) lap.t0 = run.t_s[i];
    lap.t1 = run.t_s[i];
    lap.s0 = std::min(lap.s0, s_lap);
    lap.s1 = std::max(lap.s1, s_lap);
  }
  return laps;
}

// The stretches of samples that share one set list (membership_of), [begin, stop): each
// begins with a scored sample.
using Stretch = std::pair<std::size_t, std::size_t>;
std::vector<Stretch> value_stretches(const AlignedRun& run, const std::vector<double>& e, std::size_t end,
                                     const Membership& member) {
  std::vector<Stretch> stretches;
  for (std::size_t i = 0; i < end;) {
    if (!scored_on(run, e, i)) {
      ++i;
      continue;
    }
    std::size_t stop = i + 1;
    while (stop < end && member.list_of[stop] == member.list_of[i]) ++stop;
    stretches.emplace_back(i, stop);
    i = stop;
  }
  return stretches;
}

// Every set's sums. A sample's terms (and its interval's, to the sample before it with a
// value) are worked out once and added to each set of its stretch, the sets' sums
// independent of one another (so they overlap in the processor) and each in sample order.
// An interval joins a sample to the one before it when both are in the set: within a
// stretch always, at its start when the previous stretch's list had the set. `last`: per
// set, the ordinal (among samples with a value) of its last sample so far.
std::vector<StatsAccumulator> accumulate_sets(const std::vector<double>& e, const std::vector<double>& axis,
                                              const std::vector<Stretch>& stretches, const Membership& member,
                                              std::size_t set_count) {
  std::vector<StatsAccumulator> acc(set_count);
  std::vector<std::size_t> last(set_count, SIZE_MAX);
  double e_prev = 0.0, at_prev = 0.0;  // the last value and where it was on the weighting axis
  std::size_t ordinal = 0;
  for (const auto& [begin, stop] : stretches) {
    const std::span<const uint32_t> sets = member.sets(begin);
    // A set joins the stretch's first value to the one before it only where it held that
    // one too; past the first value every set of the stretch does.
    const std::size_t first_values = ordinal;
    for (std::size_t i = begin; i < stop; ++i) {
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

// A set's statistics from its sums, with the spread about the mean, the median of |e| and
// the largest excursion's shape, for which its values are gathered, in sample order, from
// the stretches whose list has the set (a few hundred stretches: the lookup is nothing
// beside the values), into one buffer reused set after set: the size of the largest set
// (the whole run), not of all the sets' values together (4-5 times as many, each page of
// them fresh). Every set is a subset of the whole run's: one with as many samples is the
// whole run (a one-lap log's lap, a track's only kind), whose figures are known by then.
class SetStatistics {
 public:
  SetStatistics(const AlignedRun& run, const std::vector<double>& e, const std::vector<Stretch>& stretches,
                const Membership& member, const std::vector<StatsAccumulator>& acc, std::size_t whole_run_set)
      : run_(run), e_(e), stretches_(stretches), member_(member), acc_(acc) {
    reserve_with_huge_pages(scratch_, acc_[whole_run_set].samples());
    whole_run_ = of(whole_run_set);
  }
  const ErrorStats& whole_run() const { return *whole_run_; }

  ErrorStats of(std::size_t j) {
    ErrorStats st = acc_[j].result();
    if (st.samples == 0) return st;
    if (whole_run_ && st.samples == whole_run_->samples) {
      st.std_mm = whole_run_->std_mm;
      st.median_abs_mm = whole_run_->median_abs_mm;
      st.peak_at_mm = whole_run_->peak_at_mm;
      st.rebound_mm = whole_run_->rebound_mm;
      st.settle_mm = whole_run_->settle_mm;
      return st;
    }
    scratch_.clear();
    PeakTracker peak;
    std::size_t previous_stop = SIZE_MAX;
    for (const auto& [begin, stop] : stretches_) {
      const std::span<const uint32_t> sets = member_.sets(begin);
      if (std::find(sets.begin(), sets.end(), static_cast<uint32_t>(j)) == sets.end()) continue;
      if (previous_stop != SIZE_MAX && begin != previous_stop) peak.break_here();
      previous_stop = stop;
      for (std::size_t i = begin; i < stop; ++i) {
        if (!std::isfinite(e_[i])) continue;
        scratch_.push_back(e_[i]);
        peak.add(e_[i], run_.s_in_lap_mm(i));
      }
    }
    peak.write(st);
    const double mean = acc_[j].sample_mean();
    double sq = 0.0;
    for (double& v : scratch_) {
      sq += (v - mean) * (v - mean);
      v = std::abs(v);
    }
    st.std_mm = std::sqrt(sq / static_cast<double>(st.samples));
    st.median_abs_mm = median_in_place(scratch_);
    return st;
  }

 private:
  const AlignedRun& run_;
  const std::vector<double>& e_;
  const std::vector<Stretch>& stretches_;
  const Membership& member_;
  const std::vector<StatsAccumulator>& acc_;
  std::vector<double> scratch_;
  std::optional<ErrorStats> whole_run_;
};

// One channel's metrics: every set's sums in one pass over the stretches, then the
// figures of the whole run, of each region in each lap, of each lap and of each kind.
ChannelMetrics channel_metrics(const AlignedRun& run, const std::vector<double>& e, Channel name, std::size_t end,
                               double max_s, const SetLayout& layout, const Membership& member, const Track& track,
                               const MetricsOptions& opt) {
  const double L = track.length_mm;
  const std::vector<LapSpan> spans = track.closed ? lap_spans(run, e, end, layout) : std::vector<LapSpan>(layout.laps);
  const std::vector<Stretch> stretches = value_stretches(run, e, end, member);
  const std::vector<StatsAccumulator> acc = accumulate_sets(e, run.weight_axis(), stretches, member, layout.count());
  SetStatistics stats(run, e, stretches, member, acc, layout.overall());

  ChannelMetrics m;
  m.channel = name;
  m.overall = stats.whole_run();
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
      seg.stats = stats.of(layout.region(lap_number, r));
      seg.completed = max_s >= (track.closed ? lap_number * L : 0.0) + reg.s_end_mm;
      if (reg.kind == RegionKind::curve) seg.steady_state_mm = abs_mean(acc[layout.region_steady(lap_number, r)].result());
      m.segments.push_back(seg);
    }
    if (track.closed && !std::isnan(spans[l].t0)) {
      LapMetrics lap;
      lap.lap = lap_number;
      lap.t_start_s = spans[l].t0;
      lap.t_end_s = spans[l].t1;
      lap.complete = spans[l].s0 <= opt.completion_tolerance_mm && spans[l].s1 >= L - opt.completion_tolerance_mm;
      lap.stats = stats.of(layout.lap(lap_number));
      m.laps.push_back(lap);
    }
  }
  for (RegionKind kind : kRegionKinds) {
    KindMetrics& km = select_kind(m, kind);
    const std::size_t ki = static_cast<std::size_t>(kind);
    km.stats = stats.of(layout.kind(ki));
    if (kind == RegionKind::curve) km.steady_state_mm = abs_mean(acc[layout.kind_steady(ki)].result());
  }
  return m;
}

// Where the run ends: the first fall, or the line lost long enough (the robot's flag, the
// true error beyond reach, or the sensor off the line altogether, once it has been on it).
struct RunEnd {
  std::size_t end = 0;  // samples [0, end) are scored
  RunStatus status = RunStatus::completed;
  std::string reason;
};

RunEnd find_run_end(const AlignedRun& run, const MetricsOptions& opt) {
  const std::size_t n = run.t_s.size();
  RunEnd r{n, RunStatus::completed, ""};
  // Lost for a time, or without a clock over a distance travelled.
  const bool timed = run.weighting == Weighting::time;
  const std::vector<double>& axis = run.weight_axis();
  LineLossDetector loss(timed ? opt.end.lost_time_s : opt.lost_distance_mm);
  const std::vector<double>* e_true_col = run.e_true();
  bool started = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!run.pitch_deg.empty() && std::isfinite(run.pitch_deg[i]) && fallen_at(opt.end, run.pitch_deg[i])) {
      r = {i + 1, RunStatus::fell, format("|pitch| %.1f deg beyond the %.0f deg fall limit", std::abs(run.pitch_deg[i]), opt.end.fall_deg)};
      return r;
    }
    const Placement p = run.place[i];
    started = started || p == Placement::on_track;
    const bool off = started && (p == Placement::off_line || p == Placement::against_heading || p == Placement::too_fast);
    const bool flag = !run.lost_flag.empty() && run.lost_flag[i];
    std::optional<double> e_true;
    if (e_true_col && std::isfinite((*e_true_col)[i])) e_true = (*e_true_col)[i];
    if (loss.update(i, axis[i], off || line_lost_at(opt.end, flag, e_true))) {
      const std::size_t since = loss.onset_sample();
      r.status = RunStatus::track_lost;
      r.reason = timed ? format("line lost for %.2f s from s = %.0f mm", run.t_s[i] - run.t_s[since], run.s_mm[since])
                       : format("line lost over %.0f mm travelled from s = %.0f mm", axis[i] - axis[since], run.s_mm[since]);
      r.end = std::max<std::size_t>(since, 1);  // score up to the loss, not the wandering after it
      return r;
    }
  }
  return r;
}

// Where the scored samples reach (s over laps): the counts of samples used and scored,
// the greatest and least s, the run's duration and distance, and the status corrected for
// an open track the log ends short of.
struct ScoredReach {
  double max_s = 0.0;
  bool any = false;
};
ScoredReach score_reach(RunMetrics& r, const AlignedRun& run, const Track& track, std::size_t end,
                        const MetricsOptions& opt) {
  ScoredReach reach;
  double max_s = 0.0, min_s = INFINITY;
  for (std::size_t i = 0; i < run.t_s.size(); ++i) {
    if (run.place[i] != Placement::on_track) continue;
    ++r.samples_used;
    if (i >= end) continue;
    ++r.samples_scored;
    max_s = reach.any ? std::max(max_s, run.s_mm[i]) : run.s_mm[i];
    min_s = std::min(min_s, run.s_mm[i]);
    reach.any = true;
  }
  if (!reach.any) max_s = 0.0, min_s = 0.0;
  reach.max_s = max_s;
  r.max_s_mm = max_s;
  if (run.weighting == Weighting::time) r.duration_s = end > 0 ? run.t_s[end - 1] - run.t_s[0] : 0.0;
  const double L = track.length_mm;
  if (track.closed) {
    r.distance_mm = r.status == RunStatus::completed ? max_s - min_s : (end > 0 ? run.s_mm[end - 1] - min_s : 0.0);
  } else {
    r.distance_mm = end > 0 ? (r.status == RunStatus::completed ? max_s : run.s_mm[end - 1]) : 0.0;
  }
  if (!track.closed && r.status == RunStatus::completed && max_s < L - opt.completion_tolerance_mm) {
    r.status = RunStatus::track_lost;
    r.status_reason = format("the log ends at s = %.0f mm, short of the %.0f mm track", max_s, L);
  } else if (r.status == RunStatus::completed) {
    r.status_reason = track.closed ? format("drove %.0f mm round the %.0f mm loop without losing the line", r.distance_mm, L)
                                   : format("reached s = %.0f mm of %.0f mm", max_s, L);
  }
  return reach;
}

// The sets' layout: the laps present in the scored samples, a set of each, region by region.
SetLayout set_layout(const AlignedRun& run, const Track& track, std::size_t end, bool any) {
  SetLayout layout;
  layout.regions = track.regions.size();
  if (track.closed && any) {
    int lo = 1 << 30, hi = -(1 << 30);
    for (std::size_t i = 0; i < end; ++i) {
      if (run.place[i] == Placement::on_track) lo = std::min(lo, run.lap[i]), hi = std::max(hi, run.lap[i]);
    }
    layout.first_lap = lo;
    layout.laps = static_cast<std::size_t>(hi - lo + 1);
  }
  return layout;
}

// The pitch's spread and largest magnitude over the scored span.
void pitch_figures(RunMetrics& r, const AlignedRun& run, std::size_t end) {
  if (run.pitch_deg.empty() || end == 0) return;
  double sum = 0, sq = 0, mx = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < end; ++i) {
    if (!std::isfinite(run.pitch_deg[i])) continue;
    sum += run.pitch_deg[i];
    mx = std::max(mx, std::abs(run.pitch_deg[i]));
    ++count;
  }
  if (count == 0) return;
  const double mean = sum / static_cast<double>(count);
  for (std::size_t i = 0; i < end; ++i) {
    if (std::isfinite(run.pitch_deg[i])) sq += (run.pitch_deg[i] - mean) * (run.pitch_deg[i] - mean);
  }
  r.pitch_std_deg = std::sqrt(sq / static_cast<double>(count));
  r.pitch_max_abs_deg = mx;
}

// The heading error's RMS and largest magnitude over the scored samples on the track.
void heading_figures(RunMetrics& r, const AlignedRun& run, std::size_t end) {
  if (run.heading_err_rad.empty()) return;
  HeadingStats h;
  double sq = 0, mx = 0;
  for (std::size_t i = 0; i < end; ++i) {
    const double a = run.heading_err_rad[i];
    if (run.place[i] != Placement::on_track || !std::isfinite(a)) continue;
    ++h.samples;
    sq += a * a;
    mx = std::max(mx, std::abs(a));
  }
  if (h.samples > 0) {
    h.rms_deg = rad_to_deg(std::sqrt(sq / static_cast<double>(h.samples)));
    h.max_abs_deg = rad_to_deg(mx);
  }
  r.heading = h;
}

}  // namespace

// The run's end (find_run_end), where its scored samples reach, the sets each sample
// belongs to, then each channel's metrics and the pitch and heading figures.
RunMetrics compute_run_metrics(const AlignedRun& run, const Track& track, const MetricsOptions& opt) {
  RunMetrics r;
  r.track_length_mm = track.length_mm;
  r.closed = track.closed;
  r.samples_total = run.total_samples;
  r.outside = run.outside;
  r.projection = run.projection;
  r.weighting = run.weighting;
  r.regions_from = track.regions_from;
  r.segment_rule = track.segment_rule;
  r.pitch_source = run.pitch_source;
  r.s_source = run.s_source;
  r.gates = {opt, run.options};
  const RunEnd ended = find_run_end(run, opt);
  const std::size_t end = ended.end;
  r.status = ended.status;
  r.status_reason = ended.reason;
  const ScoredReach reach = score_reach(r, run, track, end, opt);
  r.scored_end = end;
  while (r.scored_end < run.place.size() && run.place[r.scored_end] != Placement::on_track) ++r.scored_end;
  const SetLayout layout = set_layout(run, track, end, reach.any);
  const Membership member = membership_of(run, end, layout, track, opt);
  // The two channels are independent reads of the same samples: for a long log the second
  // on its own thread (a short one is done before a thread would start), each with its own
  // scratch. The future joins in its destructor, also if the first throws.
  constexpr std::size_t kThreadSamples = 100000;
  const auto channel = [&](const std::vector<double>& e, Channel name) {
    return channel_metrics(run, e, name, end, reach.max_s, layout, member, track, opt);
  };
  std::future<ChannelMetrics> other;
  const bool threaded = end >= kThreadSamples;
  if (run.other_channel && threaded) {
    other = std::async(std::launch::async, channel, std::cref(run.e_other_mm), *run.other_channel);
  }
  r.primary = channel(run.e_mm, run.channel);
  // The pitch and heading figures meanwhile, on this thread (the other may still be busy).
  pitch_figures(r, run, end);
  heading_figures(r, run, end);
  if (other.valid()) {
    r.other = other.get();
  } else if (run.other_channel) {
    r.other = channel(run.e_other_mm, *run.other_channel);
  }
  for (const LapMetrics& lap : r.primary.laps) r.laps_completed += lap.complete;
  return r;
}

}  // namespace magnav
