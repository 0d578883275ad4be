// Timing of the firmware's two tasks on the ESP32's two cores, as data: when each task is
// released, how long it runs, and on which core. The simulator turns it into the moments
// at which sensors are sampled and ticks take effect.
//  - dual core (the paper): balance on core 0 every 5 ms; navigation on core 1 every
//    20 ms, its time dominated by ADC polling (channels x oversample x conversion time).
//  - single core: navigation runs inside the balance loop every fourth tick, before the
//    balance work, so the balance tick starts late by the navigation time.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "sim/rng.hpp"

namespace magnav::sim {

struct SchedulerParams {
  bool dual_core = true;
  double balance_exec_us = 700.0;         // I2C burst read + filter + control
  double balance_exec_jitter_us = 100.0;  // uniform +-
  double nav_exec_base_us = 150.0;        // estimator + PID + queue
  double adc_conversion_us = 45.0;        // one adc_oneshot_read
  double ir_read_us = 20.0;
  double release_jitter_us = 15.0;    // interrupt latency, uniform 0..this
  double nav_exec_override_us = 0.0;  // > 0: use this navigation time (studies)
};

enum class TaskId : uint8_t { balance, navigation };

struct TaskSpan {
  TaskId task;
  int core;
  int64_t start_us;
  int64_t end_us;
};

struct QueueEvent {
  int64_t t_us;
  bool send;  // false: received
};

struct Trace {
  std::vector<TaskSpan> spans;
  std::vector<QueueEvent> queue;
  std::vector<int64_t> balance_starts_us;  // every balance start of the run, for jitter
  bool dual_core = true;
};

// What happens at a moment of the timeline. In this order when two fall on the same
// microsecond: sensors are sampled before the tick that uses them.
enum class TimelineAction { capture_nav, nav_tick, capture_imu, balance_tick };

struct TimelineEvent {
  int64_t t_us;
  TimelineAction action;
};

// The two tasks' jobs on their cores: each job is released on its period (plus interrupt
// latency), starts when its core is free, samples its sensors at the start and takes
// effect at the end. Jobs are scheduled one at a time, each when the previous one ends.
class TaskTimeline {
 public:
  // nav_exec_us: the navigation job's run time; periods in microseconds.
  TaskTimeline(const SchedulerParams& p, double nav_exec_us, int64_t balance_period_us, int64_t nav_period_us, Rng rng);
  // Room for a run of this long in the trace's records: no regrowth (and its copies) on the way.
  void reserve_for_s(double run_s);
  void schedule_balance_job();
  void schedule_nav_job();
  // The earliest pending event, removed.
  TimelineEvent pop_next();
  // The next IMU capture's time when no balance tick is due before it (so no motor command
  // can come before then: the navigation task only reads), else nothing.
  std::optional<int64_t> next_imu_capture_before_any_tick_us() const;
  void note_queue_event(int64_t t_us, bool send) { trace_.queue.push_back({t_us, send}); }
  // The trace cut to [w0_us, w1_us] (the balance starts stay whole, for the jitter).
  Trace take_trace(int64_t w0_us, int64_t w1_us);
  // Largest deviation of a balance period from its nominal length, us.
  double max_balance_period_jitter_us() const;

 private:
  SchedulerParams p_;
  double nav_exec_us_;
  int64_t balance_period_us_, nav_period_us_;
  Rng rng_;
  std::vector<TimelineEvent> pending_;
  int64_t balance_k_ = 0, nav_k_ = 0;
  int64_t core_free_us_[2] = {0, 0};
  Trace trace_;
};

}  // namespace magnav::sim
