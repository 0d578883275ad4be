#include "analysis/align.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace magnav {

namespace {

const std::vector<double>* col(const TelemetryTable& t, std::string_view name) { return t.column(name); }

[[noreturn]] void refuse(const std::string& source, const std::string& why) {
  throw InputError(source + ": " + why);
}

double median_step(const std::vector<double>& t) {
  if (t.size() < 2) return 0.0;
  std::vector<double> d(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) d[i - 1] = t[i] - t[i - 1];
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

AlignedRun align_telemetry(const TelemetryTable& log, const Track& track, const AlignOptions& opt,
                           const std::string& source) {
  const auto* t = col(log, "t_s");
  const auto* e_true = col(log, "e_true_mm");
  const auto* e_est = col(log, "e_est_mm");
  const auto* sx = col(log, "sx_mm");
  const auto* sy = col(log, "sy_mm");
  if (!sx || !sy) {
    sx = col(log, "x_mm");
    sy = col(log, "y_mm");
  }
  const bool has_pose = sx && sy;
  const auto* heading = col(log, "heading_rad");
  const auto* s_odom = col(log, "s_odom_mm");
  const auto* lost = col(log, "line_lost");
  const auto* pitch = col(log, "pitch_true_deg");
  std::string pitch_source = "pitch_true_deg";
  if (!pitch) {
    pitch = col(log, "pitch_deg");
    pitch_source = pitch ? "pitch_deg" : "";
  }

  AlignedRun run;
  run.total_samples = log.rows();
  const bool truth_available = has_pose || e_true;
  bool use_truth = false;
  switch (opt.channel) {
    case ErrorChannel::automatic: use_truth = truth_available; break;
    case ErrorChannel::truth:
      if (!truth_available) refuse(source, "no ground truth: the true channel needs a pose (x_mm, y_mm) or e_true_mm");
      use_truth = true;
      break;
    case ErrorChannel::estimated:
      if (!e_est) refuse(source, "no e_est_mm column: the estimated channel needs it");
      break;
  }
  if (!use_truth && !e_est) refuse(source, "no error channel: need e_true_mm, e_est_mm or a pose");
  run.channel = use_truth ? "true" : "estimated";
  if (use_truth && e_est) run.other_channel = "estimated";
  if (!use_truth && truth_available) run.other_channel = "true";
  run.pitch_source = pitch_source;
  run.s_source = has_pose ? "pose" : "s_odom_mm";
  if (!has_pose && !s_odom) refuse(source, "no position: need x_mm/y_mm (or sx_mm/sy_mm) or s_odom_mm");

  const std::size_t n = log.rows();
  if (n < 10) refuse(source, "too few samples (" + std::to_string(n) + "; need at least 10)");
  double duration = (*t)[n - 1] - (*t)[0];
  if (!(duration > 0.0)) refuse(source, "t_s does not increase: the log spans no time");
  // A balance-rate log steps a few milliseconds; a median step of a second or more, over
  // thousands of samples, is a clock in milliseconds written into t_s.
  if (median_step(*t) >= 0.5 && n > 1000) {
    refuse(source, "t_s looks like milliseconds (median step " + std::to_string(median_step(*t)) + "), expected seconds");
  }

  double s_prev = 0.0, t_prev = (*t)[0];
  std::size_t near_start = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0.0, e_pose = 0.0;
    if (has_pose) {
      double dt = std::max(0.0, (*t)[i] - t_prev);
      double ahead = opt.window_ahead_mm + opt.max_speed_mm_s * dt;
      TrackProjection pr = project_to_track_near(track, {(*sx)[i], (*sy)[i]}, s_prev - opt.window_back_mm,
                                                 s_prev + ahead);
      if (pr.distance_mm > opt.gate_distance_mm) continue;
      if (heading) {
        double tangent = track_pose_at(track, pr.s_mm).heading_rad;
        if (std::abs(wrap_angle_rad((*heading)[i] - tangent)) > deg_to_rad(opt.gate_heading_deg)) continue;
      }
      s = pr.s_mm;
      e_pose = pr.lateral_mm;
      s_prev = std::max(s_prev, s);
      if (i < 20 && s < 0.1 * track.length_mm) ++near_start;
    } else {
      s = (*s_odom)[i] + opt.sensor_lead_mm;
    }
    t_prev = (*t)[i];
    double truth = has_pose ? e_pose : (e_true ? (*e_true)[i] : 0.0);
    run.t_s.push_back((*t)[i]);
    run.s_mm.push_back(s);
    run.e_mm.push_back(use_truth ? truth : (*e_est)[i]);
    if (!run.other_channel.empty()) run.e_other_mm.push_back(use_truth ? (*e_est)[i] : truth);
    if (truth_available) run.e_true_mm.push_back(truth);
    if (pitch) run.pitch_deg.push_back((*pitch)[i]);
    if (lost) run.lost_flag.push_back((*lost)[i] != 0.0);
  }

  const std::size_t used = run.t_s.size();
  if (used < 10 || used * 2 < n) {
    refuse(source, "only " + std::to_string(used) + " of " + std::to_string(n) +
                       " samples lie on track '" + track.name + "': is this the right track?");
  }
  if (has_pose) {
    // A robot following the line stays within centimetres of it; a typical distance of
    // many line widths means the log was recorded on another track.
    std::vector<double> dist(run.e_true_mm.size());
    for (std::size_t i = 0; i < dist.size(); ++i) dist[i] = std::abs(run.e_true_mm[i]);
    std::nth_element(dist.begin(), dist.begin() + static_cast<long>(dist.size() / 2), dist.end());
    double median = dist[dist.size() / 2];
    if (median > 4.0 * track.line_width_mm) {
      refuse(source, "the pose lies a median " + std::to_string(static_cast<long>(median)) + " mm off track '" +
                         track.name + "': is this the right track?");
    }
  }
  if (has_pose && near_start == 0) {
    refuse(source, "the log does not start near the start of track '" + track.name + "': is this the right track?");
  }
  if (!has_pose) {
    double s_max = *std::max_element(run.s_mm.begin(), run.s_mm.end());
    if (s_max > 1.25 * track.length_mm + 100.0) {
      refuse(source, "s_odom_mm reaches " + std::to_string(static_cast<long>(s_max)) + " mm on a " +
                         std::to_string(static_cast<long>(track.length_mm)) + " mm track '" + track.name +
                         "': is this the right track?");
    }
  }
  return run;
}

}  // namespace magnav
