#include "experiments/simulate_job.hpp"

#include "core/error.hpp"
#include "core/format.hpp"
#include "experiments/scoring.hpp"
#include "sim/hal_recording.hpp"
#include "sim/simulator.hpp"

namespace magnav::experiments {

std::string run_simulate_job(const SimulateJob& job, const std::function<void(const std::string&)>& log) {
  sim::ScenarioSpec spec = sim::load_scenario_spec_file(job.scenario);
  for (const std::string& e : job.sets) sim::apply_scenario_assignment(spec, e, "`set`");
  if (job.seed) spec.seed = *job.seed;
  const sim::Scenario sc = sim::compile_scenario(spec);
  // The recorded stream has no tag reads yet: a replay of a run with tags would drive
  // without them and diverge, so such a run is not recorded rather than recorded wrong.
  if (job.record_hal && !sc.layout.tags.empty()) {
    throw InputError(job.scenario +
                     ": `record_hal`: the scenario's track has RFID tags, whose reads the HAL stream does not "
                     "record yet; record a run on a track without tags");
  }
  log(format("simulate: %s (seed %llu)", sc.spec.name.c_str(), static_cast<unsigned long long>(sc.spec.seed)));
  sim::HalRecording recording;
  const sim::RunResult run = sim::run_scenario(sc, job.record_hal ? &recording : nullptr);
  const ScoredRun scored = write_run_folder(job.out, run, sc, nullptr, job.sets);
  if (job.record_hal) recording.write_file(job.out + "/hal-stream.bin");
  // "paper-ir: track_lost after 6.58 s (the simulator stopped it: track_lost), 809 of 2742 mm, RMSE 3.41 mm"
  const std::string status = run_status_name(scored.metrics.status), ended = sim::end_reason_name(run.end_reason);
  const auto& rmse = scored.metrics.primary.overall.rmse_mm;
  return format("%s: %s after %.2f s%s, %.0f of %.0f mm, RMSE %s mm", sc.spec.name.c_str(), status.c_str(),
                run.duration_s, ended == status ? "" : (" (the simulator's end: " + ended + ")").c_str(),
                scored.metrics.distance_mm, sc.track.length_mm, rmse ? format("%.2f", *rmse).c_str() : "-");
}

}  // namespace magnav::experiments
