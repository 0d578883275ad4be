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

// The run's end (find_run_end), where its scored samples reach, the pitch and heading
// figures, then the sets each sample belongs to (metric_sets) and each channel's figures.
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
  const RunEnd ended = find_run_end(run, opt);
  const std::size_t end = ended.end;
  r.status = ended.status;
  r.status_reason = ended.reason;
  const ScoredReach reach = score_reach(r, run, track, end, opt);
  r.scored_end = end;
  while (r.scored_end < run.place.size() && run.place[r.scored_end] != Placement::on_track) ++r.scored_end;
  pitch_figures(r, run, end);
  heading_figures(r, run, end);

  // The sets of the scored samples, once for both channels. The two channels are
  // independent reads of the same samples: for a long log the second on its own thread (a
  // short one is done before a thread would start), or, with one channel, its sets' order
  // statistics shared out over two. The future joins in its destructor, also if this
  // thread throws.
  const SetLayout layout = metric_sets::layout_of_sets(run, track, end);
  const Membership member = metric_sets::membership_of(run, end, layout, track, opt.steady_skip_mm);
  constexpr std::size_t kThreadSamples = 100000;
  const bool threaded = opt.parallelism.parallel() && end >= kThreadSamples;
  const auto channel = [&](const Column<double>& e, Channel name, int threads) {
    return metric_sets::channel_metrics(run, e, name, end, reach.max_s, member, layout, track,
                                        opt.completion_tolerance_mm, threads);
  };
  std::future<ChannelMetrics> other;
  if (run.other_channel) {
    other = start_beside(threaded ? opt.parallelism : Parallelism{1},
                         [&] { return channel(run.e_other_mm, *run.other_channel, 1); });
  }
  r.primary = channel(run.e_mm, run.channel, threaded && !run.other_channel ? 2 : 1);
  if (other.valid()) r.other = other.get();
  for (const LapMetrics& lap : r.primary.laps) r.laps_completed += lap.complete;
  return r;
}

}  // namespace magnav
