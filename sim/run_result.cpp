#include "sim/run_result.hpp"

namespace magnav::sim {

const char* end_reason_name(EndReason r) {
  switch (r) {
    case EndReason::completed:
      return "completed";
    case EndReason::track_lost:
      return "track_lost";
    case EndReason::fell:
      return "fell";
    case EndReason::time_limit:
      return "time_limit";
    case EndReason::never_armed:
      return "never_armed";
    case EndReason::firmware_rejected:
      return "firmware_rejected";
  }
  return "time_limit";
}

std::optional<EndReason> end_reason_from_name(std::string_view name) {
  for (EndReason r : {EndReason::completed, EndReason::track_lost, EndReason::fell, EndReason::time_limit,
                      EndReason::never_armed, EndReason::firmware_rejected}) {
    if (name == end_reason_name(r)) return r;
  }
  return std::nullopt;
}

}  // namespace magnav::sim
