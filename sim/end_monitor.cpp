#include "sim/end_monitor.hpp"

#include <cmath>

namespace magnav::sim {

void EndMonitor::observe_row(double now_s, bool line_lost_flag, double e_true_mm) {
  const bool confirmed = loss_.update(rows_++, now_s, line_lost_at(end_.rule, line_lost_flag, e_true_mm));
  if (confirmed && !lost_at_s_) lost_at_s_ = now_s;
}

std::optional<EndReason> EndMonitor::check(const RobotPhysics& physics, double now_s, double release_s,
                                           double progress_mm) const {
  if (physics.held()) {
    if (now_s > hold_time_max_s_) return EndReason::never_armed;
    return std::nullopt;
  }
  const double now = now_s - release_s;
  const PlantState& x = physics.plant();
  const bool finite = std::isfinite(x.theta_rad) && std::isfinite(x.x_m) && std::isfinite(x.y_m);
  if (!finite || fallen_at(end_.rule, x.theta_rad * kRadToDeg)) return EndReason::fell;
  if (progress_mm >= track_length_mm_ - 1e-6) {
    // At the end (a route's stop tag, say): on for after_end_s, the robot's halt in the run.
    if (!ended_at_s_) ended_at_s_ = now;
    if (now - *ended_at_s_ >= end_.after_end_s) return EndReason::completed;
    return std::nullopt;  // past the end nothing is followed, so nothing can be lost
  }
  if (lost_at_s_ && now - *lost_at_s_ >= end_.after_loss_s) return EndReason::track_lost;
  if (now >= end_.time_limit_s) return EndReason::time_limit;
  return std::nullopt;
}

}  // namespace magnav::sim
