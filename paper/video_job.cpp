#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "core/telemetry.hpp"
#include "experiments/scoring.hpp"
#include "paper/jobs.hpp"
#include "paper/paper_run.hpp"
#include "render/offscreen_gl.hpp"
#include "render/video.hpp"

namespace magnav::paper {

std::string run_video_job(const RunVideoJob& job, const Log& log) {
  const nlohmann::json metrics = parse_json_file(job.run_dir + "/metrics.json");
  if (!metrics.contains("simulation") || !metrics["simulation"].contains("scenario")) {
    throw InputError(job.run_dir + "/metrics.json: /simulation/scenario: missing (a video needs a simulated run)");
  }
  const experiments::ScoredRun scored = experiments::scored_run_from_json(metrics, job.run_dir + "/metrics.json");
  const sim::Scenario sc = experiments::scenario_of_run(scored.simulation, job.run_dir);
  const TelemetryTable telemetry = read_telemetry_csv(job.run_dir + "/telemetry.csv");
  const AlignedRun aligned = analyze_run(AnalysisInput::of_table(telemetry, sc.spec.name), sc.track,
                                         experiments::analysis_options_for(sc), AnalysisStage::aligned)
                                 .aligned;
  auto gl = render::OffscreenGl::create(job.video.width, job.video.height, job.msaa);
  const auto res = render::write_run_video(*gl, playback_of(sc, telemetry, aligned), job.out, job.video,
                                           render::video_progress_every_tenth(log, "video"));
  return render::video_summary(res, job.video);
}

}  // namespace magnav::paper
