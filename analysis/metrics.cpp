#include "analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <future>

#include "analysis/metric_sets.hpp"
#include "core/format.hpp"

namespace magnav {

bool kind_is_optional(RegionKind k) {
  return k == RegionKind::junction || k == RegionKind::branch || k == RegionKind::corner;
}

bool kind_reported(const ChannelMetrics& m, RegionKind k) {
  return !kind_is_optional(k) ||
         std::any_of(m.segments.begin(), m.segments.end(), [k](const SegmentMetrics& s) { return s.kind == k; });
}

std::optional<RunMetrics> metrics_on_channel(const RunMetrics& m, Channel channel) {
  if (m.primary.channel == channel) return m;
  if (!m.other || m.other->channel != channel) return std::nullopt;
  RunMetrics swapped = m;
  std::swap(swapped.primary, *swapped.other);
  return swapped;
}

namespace {

using metric_sets::Membership;
using metric_sets::SetLayout;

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

// Sample i is scored on channel e: on the track, with a value.
bool scored_on(const AlignedRun& run, const Column<double>& e, std::size_t i) {
  return run.place[i] == Placement::on_track && std::isfinite(e[i]);
}

// Each lap's ends: where the run crossed its start line going in and out (the time there
// interpolated between the scored samples on either side of the line; without a crossing,
// the first or last scored sample's), and whether it was driven from one crossing to the
// next. A run that starts (or ends) within the completion tolerance of the line counts as
// crossing it there: whatever the spacing of the samples, a lap is judged by the line, not
// by a sample that happens to lie near it.
struct LapSpan {
  double t0 = NAN, t1 = NAN;
  bool scored = false, entered = false, left = false;
};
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

// One channel's metrics: the figures of the whole run, of each region in each lap, of each
// lap and of each kind (metric_sets: every set's, in one pass and a share-out).
ChannelMetrics channel_metrics(const AlignedRun& run, const Column<double>& e, Channel name, std::size_t end,
                               double max_s, const SetLayout& layout, const Membership& member, const Track& track,
                               const MetricsOptions& opt, int threads) {
  const double L = track.length_mm;
  const std::vector<LapSpan> spans =
      track.closed ? lap_spans(run, e, end, layout, L, opt.completion_tolerance_mm) : std::vector<LapSpan>(layout.laps);
  const std::vector<ErrorStats> stats = metric_sets::set_figures(run, e, member, layout, threads);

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
    const std::size_t ki = static_cast<std::size_t>(kind);
    km.stats = stats[layout.kind(ki)];
    if (kind == RegionKind::curve) km.steady_state_mm = steady_state_over_curves(m.segments, steady_spans);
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
  const Column<double>& axis = run.weight_axis();
  LineLossDetector loss(timed ? opt.end.lost_time_s : opt.lost_distance_mm);
  const Column<double>* e_true_col = run.e_true();
  bool started = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!run.pitch_deg.empty() && std::isfinite(run.pitch_deg[i]) && fallen_at(opt.end, run.pitch_deg[i])) {
      r = {i + 1, RunStatus::fell,
           format("|pitch| %.1f deg beyond the %.0f deg fall limit", std::abs(run.pitch_deg[i]), opt.end.fall_deg)};
      return r;
    }
    const Placement p = run.place[i];
    started = started || p == Placement::on_track;
    const bool off =
        started && (p == Placement::off_line || p == Placement::against_heading || p == Placement::too_fast);
    const bool flag = !run.lost_flag.empty() && run.lost_flag[i];
    std::optional<double> e_true;
    if (e_true_col && std::isfinite((*e_true_col)[i])) e_true = (*e_true_col)[i];
    if (loss.update(i, axis[i], off || line_lost_at(opt.end, flag, e_true))) {
      const std::size_t since = loss.onset_sample();
      r.status = RunStatus::track_lost;
      r.reason =
          timed ? format("line lost for %.2f s from s = %.0f mm", run.t_s[i] - run.t_s[since], run.s_mm[since])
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
    r.status_reason = track.closed
                          ? format("drove %.0f mm round the %.0f mm loop without losing the line", r.distance_mm, L)
                          : format("reached s = %.0f mm of %.0f mm", max_s, L);
  }
  return reach;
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
  h.at = run.heading_at;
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
RunMetrics compute_run_metrics(const AlignedRun& run, const Track& track, const MetricsOptions& given) {
  // The line is not lost while the robot is over it: on a line wider than twice the
  // threshold (a road's), lost is off its edge, half its width from the middle.
  MetricsOptions opt = given;
  opt.end.lost_threshold_mm = std::max(opt.end.lost_threshold_mm, track.line_width_mm / 2.0);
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
  // The sets of each sample, meanwhile on another thread for a long log: of all its samples,
  // with all their laps, cut at the run's end below (unless it ended before a lap, when
  // they are worked out again for the samples before the end).
  constexpr std::size_t kThreadSamples = 100000;
  const std::size_t n = run.t_s.size();
  std::future<std::pair<SetLayout, Membership>> all_samples;
  const bool parallel = opt.parallelism.parallel();
  if (n >= kThreadSamples && parallel) {
    all_samples = start_beside(opt.parallelism, [&] {
      const SetLayout layout = metric_sets::layout_of_sets(run, track, n);
      return std::make_pair(layout, metric_sets::membership_of(run, n, layout, track, opt.steady_skip_mm));
    });
  }
  const RunEnd ended = find_run_end(run, opt);
  const std::size_t end = ended.end;
  r.status = ended.status;
  r.status_reason = ended.reason;
  const ScoredReach reach = score_reach(r, run, track, end, opt);
  r.scored_end = end;
  while (r.scored_end < run.place.size() && run.place[r.scored_end] != Placement::on_track) ++r.scored_end;
  const SetLayout layout = metric_sets::layout_of_sets(run, track, end);
  const Membership member = [&] {
    if (all_samples.valid()) {
      auto [layout_of_all, of_all] = all_samples.get();
      if (layout_of_all == layout) {
        of_all.cut_at(end);
        return std::move(of_all);
      }
    }
    return metric_sets::membership_of(run, end, layout, track, opt.steady_skip_mm);
  }();
  // The two channels are independent reads of the same samples: for a long log the second
  // on its own thread (a short one is done before a thread would start), or, with one
  // channel, its sets' order statistics shared out over two. The futures join in their
  // destructors, also if this thread throws.
  const bool threaded = parallel && end >= kThreadSamples;
  const auto channel = [&](const Column<double>& e, Channel name, int threads) {
    return channel_metrics(run, e, name, end, reach.max_s, layout, member, track, opt, threads);
  };
  std::future<ChannelMetrics> other;
  if (run.other_channel && threaded) {
    other = start_beside(opt.parallelism, [&] { return channel(run.e_other_mm, *run.other_channel, 1); });
  }
  r.primary = channel(run.e_mm, run.channel, threaded && !run.other_channel ? 2 : 1);
  // The pitch and heading figures meanwhile, on this thread (the other may still be busy).
  pitch_figures(r, run, end);
  heading_figures(r, run, end);
  if (other.valid()) {
    r.other = other.get();
  } else if (run.other_channel) {
    r.other = channel(run.e_other_mm, *run.other_channel, 1);
  }
  for (const LapMetrics& lap : r.primary.laps) r.laps_completed += lap.complete;
  return r;
}

}  // namespace magnav
