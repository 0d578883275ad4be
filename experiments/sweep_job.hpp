// `magnav sweep` as a library call: a sweep file -> runs.csv (one row per run) and
// summary.json (per grid point: runs, status counts, completion rate, column means).
#pragma once

#include <atomic>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/sweep.hpp"

namespace magnav::experiments {

struct SweepJob {
  std::string file;
  int jobs = 1;
  std::string shard = "0/1";  // "i/n": the runs with index % n == i
  std::string out = "out/sweep";
};

struct SweepJobResult {
  bool complete = true;  // false: stopped; the finished runs are kept for a resume
  std::size_t runs = 0, kept = 0, resumed = 0;
  std::string cache_dir;
  std::vector<std::string> point_lines;  // "{grid}: N runs, completion P %", one per point
};

// Parses "i/n"; throws InputError naming `shard`.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text);

// Runs the job; `log` hears progress lines (stderr in the CLI).
SweepJobResult run_sweep_job(const SweepJob& job, const std::atomic<bool>* stop,
                             const std::function<void(const std::string&)>& log);

// runs.csv and summary.json of finished runs, in memory.
std::string sweep_runs_csv(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                           const std::vector<nlohmann::json>& metrics);
nlohmann::json sweep_summary(const SweepSpec& spec, const std::string& shard, const std::vector<SweepRun>& runs,
                             const std::vector<nlohmann::json>& metrics);

}  // namespace magnav::experiments
