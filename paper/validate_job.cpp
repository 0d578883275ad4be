#include <chrono>

#include "core/atomic_file.hpp"
#include "core/format.hpp"
#include "experiments/hypotheses.hpp"
#include "experiments/validation_report.hpp"
#include "paper/jobs.hpp"
#include "paper/paper_figures.hpp"
#include "paper/table_columns.hpp"
#include "render/figure_file.hpp"

namespace magnav::paper {

std::string run_validate_job(const ValidateJob& job, const Log& log) {
  std::vector<experiments::ValidationColumn> columns;
  for (const TableColumn& c : kTableColumns)
    columns.push_back({c.key, c.name, job.scenarios + "/" + c.scenario, c.channel});
  const experiments::ValidationSpec spec = experiments::load_validation_spec(job.spec, columns);
  // Fonts first: nothing is written when a figure could not be.
  auto font = render::Font::load_default();
  const std::size_t samples = job.samples ? job.samples : spec.samples;
  log(format("validate: %zu parameter sets x %zu columns, %zu Morris trajectories over %zu parameters", samples,
             columns.size(), job.trajectories ? job.trajectories : spec.morris_trajectories, spec.parameters.size()));
  const auto t0 = std::chrono::steady_clock::now();
  std::string last_stage;
  std::size_t last_tenth = 0;
  const experiments::ValidationResult r =
      experiments::run_validation(spec, columns, job.samples, job.trajectories, job.jobs,
                                  [&](const std::string& stage, std::size_t d, std::size_t total) {
                                    const std::size_t tenth = d * 10 / total;
                                    if (stage != last_stage || tenth != last_tenth || d == total) {
                                      if (stage != last_stage || tenth > last_tenth)
                                        log(format("validate: %s %zu/%zu runs", stage.c_str(), d, total));
                                      last_stage = stage, last_tenth = tenth;
                                    }
                                  });
  const experiments::HypothesesResult h = experiments::run_hypotheses(
      spec, columns, r, samples, job.jobs, [&](const std::string& stage, std::size_t d, std::size_t total) {
        if (d == total) log(format("validate: %s: %zu runs", stage.c_str(), total));
      });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  log(format("validate: %zu runs and %zu variants in %.1f s; default model: %s", r.runs, spec.hypotheses.size(),
             seconds, h.variants[h.chosen].name.c_str()));
  if (!h.variants[h.chosen].applied)
    log("validate: warning: the rule picks " + h.variants[h.chosen].name +
        ", which the scenarios do not hold: apply its patch");
  const std::string md =
      experiments::validation_to_markdown(spec, r) + "\n" + experiments::hypotheses_summary_markdown(h);
  nlohmann::json vj = experiments::validation_to_json(spec, r);
  vj.update(experiments::hypotheses_to_json(spec, h));
  write_file_atomically(job.out + "/hypotheses.json", experiments::hypotheses_to_json(spec, h).dump(2) + "\n");
  write_file_atomically(job.out + "/hypotheses.md", experiments::hypotheses_to_markdown(spec, h));
  write_file_atomically(job.out + "/validation.json", vj.dump(2) + "\n");
  write_file_atomically(job.out + "/validation.md", md);
  write_file_atomically(job.out + "/samples.csv", experiments::validation_samples_csv(spec, r));
  render::write_figure(
      job.out, "validation-bands", 1800, 1100, font, [&](render::Canvas& c) { draw_validation_bands(c, r); }, log);
  render::write_figure(
      job.out, "validation-sensitivity", 2000, 1700, font,
      [&](render::Canvas& c) { draw_validation_sensitivity(c, spec, r); }, log);
  log("validate: wrote " + job.out);
  return md;
}

}  // namespace magnav::paper
