// Auto-tuning of scenario fields (steering gains) by Nelder–Mead in a box. Each candidate
// is scored on the same training seeds (common random numbers: the objective is a
// deterministic function of the gains), a run that does not complete scores the penalty.
// The start and the tuned point are then compared on held-out seeds and, optionally, on a
// second track, to show whether the tuning generalises or overfits the training runs.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/nelder_mead.hpp"
#include "experiments/scoring.hpp"
#include "sim/scenario.hpp"

namespace magnav::experiments {

struct TuneParam {
  std::string path;  // a scenario field (scenario.hpp), e.g. robot.firmware.steering.kp_mm_s_per_mm
  double lo = 0, hi = 0;
};

// What a candidate minimises: the mean over runs of one metric.
enum class Objective { iae, rmse, curve_steady };

struct TuneSpec {
  sim::ScenarioSpec scenario;  // read once, fixed edits (`set`) applied
  std::vector<TuneParam> params;
  Objective objective = Objective::iae;
  std::vector<uint64_t> train_seeds, held_out_seeds;
  std::string second_track;  // track file; empty: no second-track check
  int evaluations = 40;
  int jobs = 2;
};

// One comparison of the start and the tuned point on a set of runs.
struct TuneCheck {
  std::string name;  // "training seeds", "held-out seeds", "held-out seeds, figure-eight"
  std::size_t runs = 0;
  double objective_start = 0, objective_tuned = 0;
  double completion_start = 0, completion_tuned = 0;
  double rmse_start = 0, rmse_tuned = 0;            // median over completed runs
  double pitch_std_start = 0, pitch_std_tuned = 0;  // median over completed runs
};

struct TuneResult {
  std::vector<double> start, tuned;
  NelderMeadResult search;
  std::vector<TuneCheck> checks;
};

// "iae" -> Objective::iae; throws InputError naming `objective`.
Objective parse_objective(const std::string& name);
const char* objective_name(Objective o);
// The metric an objective minimises.
Metric objective_metric(Objective o);

// A spec for a scenario file: `set` edits ("PATH=VALUE", the value as JSON or else a
// string) applied and checked to load, --param bounds parsed. Throws InputError.
TuneSpec tune_spec_from(const std::string& scenario, const std::vector<std::string>& params,
                        const std::vector<std::string>& sets);

// Parses "PATH=LO:HI"; throws InputError naming the option.
TuneParam parse_tune_param(const std::string& text);

using TuneProgress = std::function<void(int evaluation, double f, double best)>;
TuneResult run_tune(const TuneSpec& spec, const TuneProgress& progress);

nlohmann::json tune_to_json(const TuneSpec& spec, const TuneResult& r);
std::string tune_summary_md(const TuneSpec& spec, const TuneResult& r);
// The tuned values as a patch a scenario file can merge ("robot." paths go to "overrides").
nlohmann::json tuned_patch(const TuneSpec& spec, const TuneResult& r);

// `magnav tune` as a library call: seeds counted from `seed` (the held-out ones follow the
// training ones), the second track resolved ("auto": tracks/figure-eight.json beside the
// scenario, "none"), then tune.json, tuned-patch.json and summary.md written into `out`.
struct TuneJob {
  std::string scenario;
  std::vector<std::string> params, sets;
  std::string objective = "iae";
  int seeds = 4, seed = 1, held_out = 20, evaluations = 40, jobs = 2;
  std::string second_track = "auto";
  std::string out = "out/tune";
};

struct TuneJobResult {
  std::string summary_md;  // also written to out/summary.md
  std::size_t params = 0;
};

TuneJobResult run_tune_job(const TuneJob& job, const std::function<void(const std::string&)>& log);

}  // namespace magnav::experiments
