// Timing of the firmware's two tasks on the ESP32's two cores, as data: when each task is
// released, how long it runs, and on which core. The simulator turns it into the moments
// at which sensors are sampled and ticks take effect.
//  - dual core (the paper): balance on core 0 every 5 ms; navigation on core 1 every
//    20 ms, its time dominated by ADC polling (channels x oversample x conversion time).
//  - single core: navigation runs inside the balance loop every fourth tick, before the
//    balance work, so the balance tick starts late by the navigation time.
#pragma once

#include <cstdint>
#include <vector>

namespace magnav::sim {

struct SchedulerParams {
  bool dual_core = true;
  double balance_exec_us = 700.0;        // I2C burst read + filter + control
  double balance_exec_jitter_us = 100.0; // uniform +-
  double nav_exec_base_us = 150.0;       // estimator + PID + queue
  double adc_conversion_us = 45.0;       // one adc_oneshot_read
  double ir_read_us = 20.0;
  double release_jitter_us = 15.0;       // interrupt latency, uniform 0..this
  double nav_exec_override_us = 0.0;     // > 0: use this navigation time (studies)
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

}  // namespace magnav::sim
