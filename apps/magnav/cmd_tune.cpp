// magnav tune SCENARIO --param PATH=LO:HI ... --objective iae|rmse|curve_steady:
// Nelder–Mead over scenario fields (the steering gains), scored on training seeds, then
// checked against the start on held-out seeds and a second track. Writes tune.json,
// summary.md and tuned-patch.json (mergeable into a scenario file).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/magnav/commands.hpp"
#include "apps/magnav/tuning.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace magnav::cli {

namespace {

struct TuneArgs {
  std::string scenario;
  std::vector<std::string> params, sets;
  std::string objective = "iae";
  int seeds = 4;
  int seed = 1;
  int held_out = 20;
  int evaluations = 40;
  std::string second_track = "auto";
  std::string out = "out/tune";
  int jobs = 2;
};

std::string second_track_file(const TuneArgs& a) {
  if (a.second_track == "none") return "";
  if (a.second_track != "auto") return a.second_track;
  const auto beside = std::filesystem::path(a.scenario).parent_path() / "tracks" / "figure-eight.json";
  return std::filesystem::exists(beside) ? beside.lexically_normal().string() : "";
}

int run_tune_command(const TuneArgs& a) {
  TuneSpec s = tune_spec_from(a.scenario, a.params, a.sets);
  s.objective = a.objective;
  objective_metric(s.objective);
  for (int k = 0; k < a.seeds; ++k) s.train_seeds.push_back(static_cast<uint64_t>(a.seed + k));
  for (int k = 0; k < a.held_out; ++k) s.held_out_seeds.push_back(static_cast<uint64_t>(a.seed + a.seeds + k));
  s.second_track = second_track_file(a);
  s.evaluations = a.evaluations;
  s.jobs = a.jobs;
  std::fprintf(stderr, "tune: %zu parameters, objective %s, %d training seeds, up to %d evaluations\n", s.params.size(),
               s.objective.c_str(), a.seeds, a.evaluations);
  const TuneResult r = run_tune(s, [&](int k, double f, double best) {
    std::fprintf(stderr, "tune: evaluation %d/%d: objective %.4g (best %.4g)\n", k, a.evaluations, f, best);
  });
  std::filesystem::create_directories(a.out);
  write_file_atomically(a.out + "/tune.json", tune_to_json(s, r).dump(2) + "\n");
  write_file_atomically(a.out + "/tuned-patch.json", tuned_patch(s, r).dump(2) + "\n");
  const std::string md = "# Tuned steering: " + a.scenario + "\n\n" + tune_summary_md(s, r);
  write_file_atomically(a.out + "/summary.md", md);
  std::printf("%s", md.c_str());
  return 0;
}

}  // namespace

void add_tune_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<TuneArgs>();
  CLI::App* c = app.add_subcommand("tune", "Auto-tune scenario fields (steering gains) by Nelder-Mead on several seeds");
  c->add_option("SCENARIO", a->scenario, "scenario JSON file")->required();
  c->add_option("--param", a->params, "PATH=LO:HI, a field of the resolved scenario to tune (repeat)")->required();
  c->add_option("--set", a->sets, "PATH=VALUE, a fixed edit before tuning (repeat), e.g. robot.firmware.steering.schedule=error");
  c->add_option("--objective", a->objective, "iae, rmse or curve_steady")->capture_default_str();
  c->add_option("--seeds", a->seeds, "training seeds per candidate")->check(CLI::Range(1, 1000))->capture_default_str();
  c->add_option("--seed", a->seed, "first training seed; held-out seeds follow the training ones")
      ->check(CLI::Range(0, 1 << 30))
      ->capture_default_str();
  c->add_option("--held-out", a->held_out, "held-out seeds for the check (0: none)")->check(CLI::Range(0, 10000))->capture_default_str();
  c->add_option("--evaluations", a->evaluations, "budget of candidate evaluations")->check(CLI::Range(2, 100000))->capture_default_str();
  c->add_option("--second-track", a->second_track,
                "track file for the held-out check; auto: tracks/figure-eight.json beside the scenario; none")
      ->capture_default_str();
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  c->add_option("--jobs,-j", a->jobs, "worker threads")->check(CLI::Range(1, 256))->capture_default_str();
  c->callback([&action, a] { action = [a] { return run_tune_command(*a); }; });
}

}  // namespace magnav::cli
