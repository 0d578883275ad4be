#include "experiments/simulate_job.hpp"

#include "core/error.hpp"
#include "core/format.hpp"
#include "experiments/scoring.hpp"
#include "sim/hal_recording.hpp"
#include "sim/simulator.hpp"

namespace magnav::experiments {

std::string run_simulate_job(const SimulateJob& job, const std::function<void(const std::string&)>& log) {
  sim::Scenario sc = sim::load_scenario_file(job.scenario);
  if (job.seed) sc.seed = *job.seed;
  // The recorded stream has no tag reads yet: a replay of a run with tags would drive
  // without them and diverge, so such a run is not recorded rather than recorded wrong.
  if (job.record_hal && !sc.layout.tags.empty()) {
    throw InputError(job.scenario + ": --record-hal: the scenario's track has RFID tags, whose reads the HAL stream does not "
                     "record yet; record a run on a track without tags");
  }
  log(format("simulate: %s (seed %llu)", sc.name.c_str(), static_cast<unsigned long long>(sc.seed)));
  sim::HalRecording recording;
  const sim::RunResult run = sim::run_scenario(sc, job.record_hal ? &recording : nullptr);
  const ScoredRun scored = write_run_folder(job.out, run, sc);
  if (job.record_hal) recording.write_file(job.out + "/hal-stream.bin");
  const auto& rmse = scored.metrics.primary.overall.rmse_mm;
  const nlohmann::json rmse_text = rmse ? nlohmann::json(*rmse) : nlohmann::json();
  return format("%s: %s, %s after %.2f s, %.0f of %.0f mm, RMSE %s mm", sc.name.c_str(), run_status_name(scored.metrics.status),
                sim::end_reason_name(run.end_reason), run.duration_s, scored.metrics.distance_mm, sc.track.length_mm,
                rmse ? rmse_text.dump().c_str() : "-");
}

}  // namespace magnav::experiments
