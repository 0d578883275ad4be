// magnav simulate SCENARIO.json [--seed N] [--out DIR]: one run of the simulator, the
// firmware inside it, scored by the analysis library.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "analysis/analyze.hpp"
#include "analysis/report.hpp"
#include "apps/magnav/commands.hpp"
#include "apps/magnav/run_scoring.hpp"
#include "core/atomic_file.hpp"
#include "core/telemetry.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "sim/trace_json.hpp"

namespace magnav::cli {

namespace {

struct SimulateArgs {
  std::string scenario;
  std::optional<uint64_t> seed;
  std::string out = "out/run";
};

int run_simulate(const SimulateArgs& a) {
  nlohmann::json doc = sim::resolve_scenario_file(a.scenario);
  if (a.seed) doc["seed"] = *a.seed;
  sim::Scenario sc = sim::scenario_from_resolved(doc, a.scenario);
  std::fprintf(stderr, "simulate: %s (seed %llu)\n", sc.name.c_str(), static_cast<unsigned long long>(sc.seed));
  sim::RunResult run = sim::run_scenario(sc);
  ScoredRun scored = write_run_folder(a.out, run, sc);
  std::printf("%s: %s, %s after %.2f s, %.0f of %.0f mm, RMSE %s mm\n", sc.name.c_str(),
              scored.metrics["status"].get<std::string>().c_str(), run.end_reason.c_str(), run.duration_s,
              scored.metrics["distance_mm"].get<double>(), sc.track.length_mm,
              scored.metrics["overall"]["rmse_mm"].is_null() ? "-" : scored.metrics["overall"]["rmse_mm"].dump().c_str());
  return 0;
}

}  // namespace

void add_simulate_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* c = app.add_subcommand("simulate", "Run one scenario: telemetry.csv, metrics.json, trace.json");
  c->add_option("SCENARIO", a->scenario, "scenario JSON file")->required();
  c->add_option("--seed", a->seed, "override the scenario's seed");
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  c->callback([&action, a] { action = [a] { return run_simulate(*a); }; });
}

}  // namespace magnav::cli
