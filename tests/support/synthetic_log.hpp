// Synthetic telemetry along a track with analytically known answers.
#pragma once

#include <functional>

#include "core/telemetry.hpp"
#include "core/track.hpp"
#include "core/track_file.hpp"
#include "tests/support/test_support.hpp"

namespace magnav::test {

// The paper's track (scenarios/tracks/paper.json), loaded once: what most synthetic logs run along.
inline const Track& paper_track() {
  static const Track t = load_track_file(source_path("scenarios/tracks/paper.json"));
  return t;
}

struct SyntheticLog {
  double speed_mm_s = 140.0;
  double dt_s = 0.005;
  double s_end_mm = -1.0;  // where the log stops; < 0: the track's end
  bool pose = false;       // write sx_mm/sy_mm from the track at s, offset by e_true
  bool truth = true;       // write e_true_mm
  bool estimate = false;   // write e_est_mm (= e_est(s, t))
  std::function<double(double s, double t)> e_true = [](double, double) { return 0.0; };
  std::function<double(double s, double t)> e_est = [](double, double) { return 0.0; };
  std::function<double(double t)> pitch_deg;  // empty: no pitch column
  std::function<double(int i)> step_s;        // empty: constant dt_s
};

inline TelemetryTable make_log(const Track& track, const SyntheticLog& spec) {
  TelemetryTable t;
  int ct = t.add_column("t_s"), cs = t.add_column("s_odom_mm");
  int cx = spec.pose ? t.add_column("sx_mm") : -1, cy = spec.pose ? t.add_column("sy_mm") : -1;
  int ce = spec.truth ? t.add_column("e_true_mm") : -1;
  int cest = spec.estimate ? t.add_column("e_est_mm") : -1;
  int cp = spec.pitch_deg ? t.add_column("pitch_deg") : -1;
  double s_end = spec.s_end_mm < 0 ? track.length_mm : spec.s_end_mm;
  double time = 0.0;
  for (int i = 0;; ++i) {
    double s = spec.speed_mm_s * time;
    if (s > s_end + 1e-9) break;
    double e = spec.e_true(s, time);
    t.columns[ct].push_back(time);
    t.columns[cs].push_back(s);
    if (spec.pose) {
      Pose2 p = track_pose_at(track, s);
      Vec2 q = p.position + e * left_normal(p.heading_rad);
      t.columns[cx].push_back(q.x_mm);
      t.columns[cy].push_back(q.y_mm);
    }
    if (ce >= 0) t.columns[ce].push_back(e);
    if (cest >= 0) t.columns[cest].push_back(spec.e_est(s, time));
    if (cp >= 0) t.columns[cp].push_back(spec.pitch_deg(time));
    time += spec.step_s ? spec.step_s(i) : spec.dt_s;
  }
  return t;
}

}  // namespace magnav::test
