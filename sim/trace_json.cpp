#include "sim/trace_json.hpp"

namespace magnav::sim {

nlohmann::json trace_to_json(const RunResult& run, const ScenarioSpec& sc) {
  nlohmann::json spans = nlohmann::json::array();
  for (const TaskSpan& s : run.trace.spans) {
    spans.push_back({{"task", s.task == TaskId::balance ? "balance" : "navigation"},
                     {"core", s.core},
                     {"start_us", s.start_us},
                     {"end_us", s.end_us}});
  }
  nlohmann::json queue = nlohmann::json::array();
  for (const QueueEvent& e : run.trace.queue)
    queue.push_back({{"t_us", e.t_us}, {"event", e.send ? "send" : "receive"}});
  return {{"scenario", sc.name},
          {"dual_core", run.trace.dual_core},
          {"balance_period_us", static_cast<int>(1e6 / sc.robot.firmware.balance.rate_hz)},
          {"navigation_period_us", static_cast<int>(1e6 / sc.robot.firmware.steering.rate_hz)},
          {"release_us", static_cast<int64_t>(run.release_time_s * 1e6)},
          {"max_balance_period_jitter_us", run.max_balance_period_jitter_us},
          {"spans", spans},
          {"queue", queue}};
}

}  // namespace magnav::sim
