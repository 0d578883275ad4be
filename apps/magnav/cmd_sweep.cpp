// magnav sweep SWEEP.json --jobs N [--shard i/n] [--out DIR]: seeds x grid on a thread
// pool; runs.csv (one row per run) and summary.json (per grid point).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>

#include "apps/magnav/commands.hpp"
#include "experiments/sweep_job.hpp"

namespace magnav::cli {

namespace {

// Set by SIGTERM/SIGINT: the sweep stops handing out runs and keeps what it finished.
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

int run_sweep_command(const experiments::SweepJob& job) {
  g_stop = false;
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGINT, on_stop_signal);
  const experiments::SweepJobResult r = experiments::run_sweep_job(job, &g_stop, log_to_stderr);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
  if (r.resumed > 0) std::fprintf(stderr, "sweep: resumed %zu runs already in %s\n", r.resumed, r.cache_dir.c_str());
  if (!r.complete) {
    std::fprintf(stderr, "sweep: stopped with %zu of %zu runs done (kept in %s); run again to resume\n", r.kept, r.runs,
                 r.cache_dir.c_str());
    return 143;
  }
  for (const std::string& line : r.point_lines) std::printf("%s\n", line.c_str());
  std::fprintf(stderr, "sweep: wrote %s\n", job.out.c_str());
  return 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<experiments::SweepJob>();
  CLI::App* c = app.add_subcommand("sweep", "Seeds x parameter grid in parallel: runs.csv and summary.json");
  c->add_option("SWEEP", a->file, "sweep JSON file")->required();
  c->add_option("--jobs,-j", a->jobs, "worker threads")->check(CLI::Range(1, 256))->capture_default_str();
  c->add_option("--shard", a->shard, "run only runs with index % n == i (i/n)")->capture_default_str();
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  c->callback([&action, a] { action = [a] { return run_sweep_command(*a); }; });
}

}  // namespace magnav::cli
