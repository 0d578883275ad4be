// magnav sweep SWEEP.json --jobs N [--shard i/n] [--out DIR]: seeds x grid on a thread
// pool; runs.csv (one row per run) and summary.json (per grid point).
// magnav sweep merge DIR... [--out DIR]: shards' outputs -> the one process's files.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>

#include "apps/magnav/commands.hpp"
#include "experiments/sweep_job.hpp"
#include "experiments/sweep_merge.hpp"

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
  c->add_option("SWEEP", a->file, "sweep JSON file");
  c->add_option("--jobs,-j", a->jobs, "worker threads")->check(CLI::Range(1, 256))->capture_default_str();
  c->add_option("--shard", a->shard, "run only runs with index % n == i (i/n)")->capture_default_str();
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  auto dry_run = std::make_shared<bool>(false);
  c->add_flag("--dry-run", *dry_run, "check the sweep file and count its runs; run nothing");

  auto m = std::make_shared<experiments::SweepMergeJob>();
  CLI::App* merge =
      c->add_subcommand("merge", "Combine the output folders of sweep --shard i/n into one sweep's files");
  merge->add_option("DIR", m->shard_dirs, "each shard's output folder")->required();
  merge->add_option("--sweep", m->sweep_file, "the sweep file (default: the one the shards name)");
  merge->add_option("--out", m->out, "output folder")->capture_default_str();
  merge->callback([&action, m] {
    action = [m] {
      const experiments::SweepMergeResult r = experiments::run_sweep_merge_job(*m);
      std::fprintf(stderr, "sweep merge: %zu shards, %zu runs -> %s\n", r.shards, r.runs, m->out.c_str());
      return 0;
    };
  });
  c->callback([&action, a, merge, dry_run] {
    if (merge->parsed()) return;
    if (a->file.empty()) throw CLI::RequiredError("SWEEP");
    if (*dry_run) {
      action = [a] {
        const auto [shard, shards] = experiments::parse_shard(a->shard);
        const experiments::SweepSpec spec = experiments::load_sweep_file(a->file);
        std::size_t mine = 0, all = 0;
        for (const auto& r : experiments::expand_sweep(spec)) mine += r.index % shards == shard, ++all;
        std::printf("sweep %s: %zu runs, %zu in shard %s\n", spec.name.c_str(), all, mine, a->shard.c_str());
        return 0;
      };
      return;
    }
    action = [a] { return run_sweep_command(*a); };
  });
}

}  // namespace magnav::cli
