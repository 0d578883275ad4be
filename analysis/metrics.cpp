#include "core/format.hpp"
#include "analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace magnav {

template <class M>
auto& select_kind(M& m, RegionKind kind) {
  switch (kind) {
    case RegionKind::straight: return m.straight;
    case RegionKind::turn90: return m.turn90;
    case RegionKind::light_zone: return m.light_zone;
    case RegionKind::curve: return m.curve;
  }
  return m.straight;
}

const KindMetrics& kind_metrics(const ChannelMetrics& m, RegionKind kind) { return select_kind(m, kind); }

namespace {

// Accumulates error statistics over the sample pairs (i, i+1) that both belong to a set.
class StatsAccumulator {
 public:
  void add_sample(double e) {
    ++samples_;
    max_abs_ = std::max(max_abs_, std::abs(e));
    sum_e_ += e;
    sum_abs_ += std::abs(e);
    sum_sq_ += e * e;
  }
  void add_interval(double e0, double e1, double dt) {
    time_ += dt;
    int_abs_ += 0.5 * (abs_integrand(e0, e1)) * dt;
    int_sq_ += 0.5 * (e0 * e0 + e1 * e1) * dt;
    int_e_ += 0.5 * (e0 + e1) * dt;
  }
  ErrorStats result() const {
    ErrorStats s;
    s.samples = samples_;
    s.time_s = time_;
    s.iae_mm_s = int_abs_;
    if (samples_ == 0) return s;
    s.max_abs_mm = max_abs_;
    if (time_ > 0.0) {
      s.rmse_mm = std::sqrt(int_sq_ / time_);
      s.mean_abs_mm = int_abs_ / time_;
      s.mean_signed_mm = int_e_ / time_;
    } else {  // a single instant: sample averages
      double n = static_cast<double>(samples_);
      s.rmse_mm = std::sqrt(sum_sq_ / n);
      s.mean_abs_mm = sum_abs_ / n;
      s.mean_signed_mm = sum_e_ / n;
    }
    return s;
  }

 private:
  // ∫|e| over a linear piece: where it changes sign, |e| is two triangles.
  static double abs_integrand(double e0, double e1) {
    if ((e0 >= 0) == (e1 >= 0)) return std::abs(e0) + std::abs(e1);
    return (e0 * e0 + e1 * e1) / (std::abs(e0) + std::abs(e1));
  }
  std::size_t samples_ = 0;
  double max_abs_ = 0.0, sum_e_ = 0.0, sum_abs_ = 0.0, sum_sq_ = 0.0;
  double time_ = 0.0, int_abs_ = 0.0, int_sq_ = 0.0, int_e_ = 0.0;
};

std::optional<double> abs_mean(const ErrorStats& s) {
  if (!s.mean_signed_mm) return std::nullopt;
  return std::abs(*s.mean_signed_mm);
}

constexpr RegionKind kKinds[] = {RegionKind::straight, RegionKind::turn90, RegionKind::light_zone, RegionKind::curve};

// All statistics of one error channel in a single pass over the samples. The sets are:
// the whole run; each region, whole and from steady_skip_mm in; each kind, likewise.
ChannelMetrics channel_metrics(const AlignedRun& run, const std::vector<double>& e, const std::string& name,
                               std::size_t end, double max_s, const Track& track, const MetricsOptions& opt) {
  const std::size_t R = track.regions.size();
  const std::size_t kOverall = 0, kRegion = 1, kRegionSteady = 1 + R, kKind = 1 + 2 * R, kKindSteady = kKind + 4;
  const std::size_t n_sets = kKindSteady + 4;
  std::vector<StatsAccumulator> acc(n_sets);
  std::vector<char> in(n_sets, 0), was(n_sets, 0);
  for (std::size_t i = 0; i < end; ++i) {
    const double s = run.s_mm[i];
    std::fill(in.begin(), in.end(), 0);
    in[kOverall] = 1;
    for (std::size_t r = 0; r < R; ++r) {
      const TrackRegion& reg = track.regions[r];
      const std::size_t k = static_cast<std::size_t>(reg.kind);
      if (s >= reg.s_start_mm && s <= reg.s_end_mm) in[kRegion + r] = in[kKind + k] = 1;
      if (s >= reg.s_start_mm + opt.steady_skip_mm && s <= reg.s_end_mm) in[kRegionSteady + r] = in[kKindSteady + k] = 1;
    }
    for (std::size_t j = 0; j < n_sets; ++j) {
      if (!in[j]) continue;
      acc[j].add_sample(e[i]);
      if (was[j]) acc[j].add_interval(e[i - 1], e[i], run.t_s[i] - run.t_s[i - 1]);
    }
    std::swap(in, was);
  }

  ChannelMetrics m;
  m.channel = name;
  m.overall = acc[kOverall].result();
  for (std::size_t r = 0; r < R; ++r) {
    const TrackRegion& reg = track.regions[r];
    SegmentMetrics seg;
    seg.name = reg.name;
    seg.kind = reg.kind;
    seg.s_start_mm = reg.s_start_mm;
    seg.s_end_mm = reg.s_end_mm;
    seg.stats = acc[kRegion + r].result();
    seg.completed = max_s >= reg.s_end_mm;
    if (reg.kind == RegionKind::curve) seg.steady_state_mm = abs_mean(acc[kRegionSteady + r].result());
    m.segments.push_back(seg);
  }
  for (RegionKind k : kKinds) {
    KindMetrics& km = select_kind(m, k);
    const std::size_t ki = static_cast<std::size_t>(k);
    km.stats = acc[kKind + ki].result();
    if (k == RegionKind::curve) km.steady_state_mm = abs_mean(acc[kKindSteady + ki].result());
  }
  return m;
}

}  // namespace

RunMetrics compute_run_metrics(const AlignedRun& run, const Track& track, const MetricsOptions& opt) {
  RunMetrics r;
  const std::size_t n = run.t_s.size();
  r.track_length_mm = track.length_mm;
  r.samples_total = run.total_samples;
  r.samples_used = n;
  r.pitch_source = run.pitch_source;
  r.s_source = run.s_source;

  // Find the first event that ends the run: a fall, or the line lost for long enough.
  std::size_t end = n;
  r.status = RunStatus::completed;
  LineLossDetector loss(opt.end.lost_time_s);
  for (std::size_t i = 0; i < n; ++i) {
    if (!run.pitch_deg.empty() && fallen_at(opt.end, run.pitch_deg[i])) {
      r.status = RunStatus::fell;
      r.status_reason = format("|pitch| %.1f deg beyond the %.0f deg fall limit", std::abs(run.pitch_deg[i]), opt.end.fall_deg);
      end = i + 1;
      break;
    }
    const bool flag = !run.lost_flag.empty() && run.lost_flag[i];
    const std::optional<double> e_true = run.e_true_mm.empty() ? std::nullopt : std::optional<double>(run.e_true_mm[i]);
    if (loss.update(i, run.t_s[i], line_lost_at(opt.end, flag, e_true))) {
      const std::size_t since = loss.onset_sample();
      r.status = RunStatus::track_lost;
      r.status_reason = format("line lost for %.2f s from s = %.0f mm", run.t_s[i] - run.t_s[since], run.s_mm[since]);
      end = std::max<std::size_t>(since, 1);  // score up to the loss, not the wandering after it
      break;
    }
  }
  r.samples_scored = end;
  double max_s = 0.0;
  for (std::size_t i = 0; i < end; ++i) max_s = std::max(max_s, run.s_mm[i]);
  r.max_s_mm = max_s;
  r.distance_mm = end > 0 ? (r.status == RunStatus::completed ? max_s : run.s_mm[end - 1]) : 0.0;
  r.duration_s = end > 0 ? run.t_s[end - 1] - run.t_s[0] : 0.0;
  if (r.status == RunStatus::completed && max_s < track.length_mm - opt.completion_tolerance_mm) {
    r.status = RunStatus::track_lost;
    r.status_reason = format("the log ends at s = %.0f mm, short of the %.0f mm track", max_s, track.length_mm);
  } else if (r.status == RunStatus::completed) {
    r.status_reason = format("reached s = %.0f mm of %.0f mm", max_s, track.length_mm);
  }

  r.primary = channel_metrics(run, run.e_mm, run.channel, end, max_s, track, opt);
  if (!run.other_channel.empty()) r.other = channel_metrics(run, run.e_other_mm, run.other_channel, end, max_s, track, opt);

  if (!run.pitch_deg.empty() && end > 0) {
    double sum = 0, sq = 0, mx = 0;
    for (std::size_t i = 0; i < end; ++i) {
      sum += run.pitch_deg[i];
      mx = std::max(mx, std::abs(run.pitch_deg[i]));
    }
    double mean = sum / static_cast<double>(end);
    for (std::size_t i = 0; i < end; ++i) sq += (run.pitch_deg[i] - mean) * (run.pitch_deg[i] - mean);
    r.pitch_std_deg = std::sqrt(sq / static_cast<double>(end));
    r.pitch_max_abs_deg = mx;
  }
  return r;
}

}  // namespace magnav
