// `magnav sweep merge DIR...`: the outputs of `magnav sweep --shard i/n` (on one machine or
// as the tasks of a cluster job array) combined into the runs.csv and summary.json that one
// process would have written, byte for byte. Each shard's DIR/shard.json says which sweep
// (its fingerprint) and which shard it holds; its DIR/runs/ cache holds each finished run.
// Shards of different sweeps, a shard given twice, a missing shard and a missing run are
// refused with a message that names them.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/sweep.hpp"

namespace magnav::experiments {

// What DIR/shard.json records.
nlohmann::json sweep_shard_manifest(const SweepSpec& spec, const std::string& shard, std::size_t runs);

struct SweepMergeJob {
  std::vector<std::string> shard_dirs;
  std::string sweep_file;  // "": the one the shards name
  std::string out = "out/sweep";
};

struct SweepMergeResult {
  std::size_t shards = 0, runs = 0;
};

// Throws InputError (naming the shard folder or file) when the shards do not make one sweep.
SweepMergeResult run_sweep_merge_job(const SweepMergeJob& job);

}  // namespace magnav::experiments
