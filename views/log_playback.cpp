#include "views/log_playback.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/stats.hpp"

namespace magnav::views {

namespace {

const Column<double>* col(const TelemetryTable& t, TelemetryColumn c) {
  const auto* v = t.column(c);
  return v && std::any_of(v->begin(), v->end(), [](double x) { return std::isfinite(x); }) ? v : nullptr;
}

// A value that may be missing: the last one seen.
double held(const Column<double>* v, std::size_t i, double& last) {
  if (v && std::isfinite((*v)[i])) last = (*v)[i];
  return last;
}

}  // namespace

render::RunPlayback playback_of_log(const TelemetryTable& log, const AlignedRun& aligned, const Track& track,
                                    const std::string& name, LogLook look, const std::string& source) {
  const auto *t = col(log, TelemetryColumn::t_s), *x = col(log, TelemetryColumn::x_mm),
             *y = col(log, TelemetryColumn::y_mm);
  const auto *sx = col(log, TelemetryColumn::sx_mm), *sy = col(log, TelemetryColumn::sy_mm);
  const auto *heading = col(log, TelemetryColumn::heading_rad), *s_odom = col(log, TelemetryColumn::s_odom_mm);
  const auto *vl = col(log, TelemetryColumn::v_left_sps), *vr = col(log, TelemetryColumn::v_right_sps);
  const auto* pitch = col(log, TelemetryColumn::pitch_true_deg) ? col(log, TelemetryColumn::pitch_true_deg)
                                                                : col(log, TelemetryColumn::pitch_deg);
  const bool axle_pose = x && y, sensor_pose = sx && sy;
  if (!t) throw InputError(source + ": a video plays a log in time, and this one has no clock (t_s or t_ms)");
  if (!axle_pose && !sensor_pose) {
    throw InputError(source + ": a video needs a pose (x_mm, y_mm of the axle or sx_mm, sy_mm of the sensor)");
  }
  const std::size_t n = log.rows();
  if (axle_pose && sensor_pose) {
    std::vector<double> d;
    for (std::size_t i = 0; i < n; ++i) {
      const double k = std::hypot((*sx)[i] - (*x)[i], (*sy)[i] - (*y)[i]);
      if (std::isfinite(k)) d.push_back(k);
    }
    if (!d.empty()) look.look.lookahead_mm = median_of(d);
  }
  render::RunPlayback p;
  p.name = name;
  p.track = track;
  p.look = look.look;
  p.magnetic_strip = false;  // a logged robot follows a line of unknown make: drawn as tape
  double px = 0, py = 0, last_h = track.start.heading_rad, last_pitch = 0, last_odom = 0, wl = 0, wr = 0, driven = 0;
  Vec2 anchor{NAN, NAN};  // where the heading was last taken from the path
  for (std::size_t i = 0; i < n; ++i) {
    // The point the log gives, the heading (the log's, or the way the point has moved over
    // the last few millimetres).
    const Vec2 q{held(axle_pose ? x : sx, i, px), held(axle_pose ? y : sy, i, py)};
    if (heading) {
      held(heading, i, last_h);
    } else if (!std::isfinite(anchor.x_mm)) {
      anchor = q;
    } else if (norm(q - anchor) > 3.0) {
      last_h = std::atan2(q.y_mm - anchor.y_mm, q.x_mm - anchor.x_mm);
      anchor = q;
    }
    const Vec2 axle = axle_pose ? q : q - look.look.lookahead_mm * unit_from_heading(last_h);
    double sxh = q.x_mm, syh = q.y_mm;
    const Vec2 sensor = sensor_pose ? Vec2{held(sx, i, sxh), held(sy, i, syh)}
                                    : axle + look.look.lookahead_mm * unit_from_heading(last_h);
    // The wheels: step rates, else odometry, else the distance the axle has moved.
    const double r = look.look.wheel_radius_mm;
    if (vl && vr && i > 0) {
      const double dt = (*t)[i] - (*t)[i - 1];
      const double a = std::isfinite((*vl)[i - 1]) ? (*vl)[i - 1] : 0.0,
                   b = std::isfinite((*vr)[i - 1]) ? (*vr)[i - 1] : 0.0;
      wl += render::wheel_turn_rad(a, dt, look.steps_per_rev);
      wr += render::wheel_turn_rad(b, dt, look.steps_per_rev);
    } else if (s_odom && !(vl && vr)) {
      wl = wr = held(s_odom, i, last_odom) / r;
    } else if (!(vl && vr) && i > 0) {
      driven += norm(axle - Vec2{p.poses.back().x_mm, p.poses.back().y_mm});
      wl = wr = driven / r;
    }
    p.t_s.push_back((*t)[i] - (*t)[0]);
    p.poses.push_back({axle.x_mm, axle.y_mm, last_h, held(pitch, i, last_pitch) * kPi / 180, wl, wr});
    p.sensor_mm.push_back(sensor);
  }
  // The robot's own lost flag, where it logs one (its line_state has no meaning we know).
  if (const auto* lost = col(log, TelemetryColumn::line_lost)) p.line_lost.assign(lost->begin(), lost->end());
  // Progress and error for the display, per sample (within the lap on a loop).
  for (std::size_t i = 0; i < aligned.s_mm.size(); ++i) {
    p.s_mm.push_back(aligned.s_in_lap_mm(i));
    p.error_mm.push_back(aligned.e_mm[i]);
  }
  return p;
}

}  // namespace magnav::views
