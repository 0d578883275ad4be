#include "core/run_status.hpp"

namespace magnav {

const char* run_status_name(RunStatus s) {
  switch (s) {
    case RunStatus::completed:
      return "completed";
    case RunStatus::track_lost:
      return "track_lost";
    case RunStatus::fell:
      return "fell";
  }
  return "completed";
}

std::optional<RunStatus> run_status_from_name(std::string_view name) {
  for (RunStatus s : {RunStatus::completed, RunStatus::track_lost, RunStatus::fell}) {
    if (name == run_status_name(s)) return s;
  }
  return std::nullopt;
}

}  // namespace magnav
