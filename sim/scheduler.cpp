#include "sim/scheduler.hpp"

#include <algorithm>
#include <cmath>

namespace magnav::sim {

TaskTimeline::TaskTimeline(const SchedulerParams& p, double nav_exec_us, int64_t balance_period_us,
                           int64_t nav_period_us, Rng rng)
    : p_(p),
      nav_exec_us_(nav_exec_us),
      balance_period_us_(balance_period_us),
      nav_period_us_(nav_period_us),
      rng_(rng) {
  trace_.dual_core = p.dual_core;
}

void TaskTimeline::reserve_for_s(double run_s) {
  const auto jobs = [&](int64_t period_us) {
    return static_cast<std::size_t>(run_s * 1e6 / static_cast<double>(period_us)) + 2;
  };
  const std::size_t balance = jobs(balance_period_us_), nav = jobs(nav_period_us_);
  trace_.spans.reserve(balance + nav);
  trace_.queue.reserve(balance + nav);
  trace_.balance_starts_us.reserve(balance);
  pending_.reserve(8);
}

void TaskTimeline::schedule_balance_job() {
  const int64_t release = balance_k_ * balance_period_us_ + static_cast<int64_t>(rng_.uniform(0, p_.release_jitter_us));
  int64_t start = std::max(release, core_free_us_[0]);
  if (!p_.dual_core && balance_k_ % 4 == 0) {
    // Single core: navigation first, inside the same loop pass.
    const int64_t nav_end = start + static_cast<int64_t>(nav_exec_us_);
    pending_.push_back({start, TimelineAction::capture_nav});
    pending_.push_back({nav_end, TimelineAction::nav_tick});
    trace_.spans.push_back({TaskId::navigation, 0, start, nav_end});
    start = nav_end;
  }
  const double exec_us = p_.balance_exec_us + rng_.uniform(-p_.balance_exec_jitter_us, p_.balance_exec_jitter_us);
  const int64_t end = start + static_cast<int64_t>(exec_us);
  pending_.push_back({start, TimelineAction::capture_imu});
  pending_.push_back({end, TimelineAction::balance_tick});
  trace_.spans.push_back({TaskId::balance, 0, start, end});
  trace_.balance_starts_us.push_back(start);
  core_free_us_[0] = end;
  ++balance_k_;
}

void TaskTimeline::schedule_nav_job() {
  // Core 1 starts its schedule a millisecond after core 0, as the second task created.
  const int64_t release = 1000 + nav_k_ * nav_period_us_ + static_cast<int64_t>(rng_.uniform(0, p_.release_jitter_us));
  const int64_t start = std::max(release, core_free_us_[1]);
  const int64_t end = start + static_cast<int64_t>(nav_exec_us_);
  pending_.push_back({start, TimelineAction::capture_nav});
  pending_.push_back({end, TimelineAction::nav_tick});
  trace_.spans.push_back({TaskId::navigation, 1, start, end});
  core_free_us_[1] = end;
  ++nav_k_;
}

TimelineEvent TaskTimeline::pop_next() {
  auto it = std::min_element(pending_.begin(), pending_.end(), [](const TimelineEvent& a, const TimelineEvent& b) {
    return a.t_us < b.t_us || (a.t_us == b.t_us && a.action < b.action);
  });
  const TimelineEvent ev = *it;
  pending_.erase(it);
  return ev;
}

std::optional<int64_t> TaskTimeline::next_imu_capture_before_any_tick_us() const {
  std::optional<int64_t> capture, tick;
  for (const TimelineEvent& e : pending_) {
    if (e.action == TimelineAction::capture_imu && (!capture || e.t_us < *capture)) capture = e.t_us;
    if (e.action == TimelineAction::balance_tick && (!tick || e.t_us < *tick)) tick = e.t_us;
  }
  if (!capture || (tick && *tick <= *capture)) return std::nullopt;
  return capture;
}

Trace TaskTimeline::take_trace(int64_t w0, int64_t w1) {
  auto outside_span = [&](const TaskSpan& s) { return s.end_us < w0 || s.start_us > w1; };
  auto outside_event = [&](const QueueEvent& e) { return e.t_us < w0 || e.t_us > w1; };
  auto& spans = trace_.spans;
  spans.erase(std::remove_if(spans.begin(), spans.end(), outside_span), spans.end());
  auto& q = trace_.queue;
  q.erase(std::remove_if(q.begin(), q.end(), outside_event), q.end());
  return std::move(trace_);
}

double TaskTimeline::max_balance_period_jitter_us() const {
  const auto& starts = trace_.balance_starts_us;
  const double period = static_cast<double>(balance_period_us_);
  double worst = 0.0;
  for (std::size_t i = 1; i < starts.size(); ++i) {
    worst = std::max(worst, std::abs(static_cast<double>(starts[i] - starts[i - 1]) - period));
  }
  return worst;
}

}  // namespace magnav::sim
