#include "experiments/sweep_merge.hpp"

#include <filesystem>
#include <map>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "experiments/run_cache.hpp"
#include "experiments/sweep_job.hpp"

namespace magnav::experiments {

namespace {

struct Shard {
  std::string dir;
  std::string fingerprint, file;
  std::size_t index = 0, count = 1;
  std::string scenario;  // the sweep's scenario as the shard's summary.json names it ("" if it does not)
};

Shard read_shard(const std::string& dir) {
  const std::string path = dir + "/shard.json";
  if (!std::filesystem::exists(path)) {
    throw InputError(dir + ": no shard.json: not the output folder of `magnav sweep` (give the `out` of each shard)");
  }
  const nlohmann::json m = parse_json_file(path);
  Shard s;
  s.dir = dir;
  try {
    s.fingerprint = m.at("fingerprint").get<std::string>();
    s.file = m.at("file").get<std::string>();
    std::tie(s.index, s.count) = parse_shard(m.at("shard").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a shard manifest (" + e.what() + ")");
  } catch (const InputError& e) {
    throw InputError(path + ": /shard: " + e.what());
  }
  // The shard's process named the scenario as its sweep file did (not as the absolute path
  // the merge loads the sweep by): the merged summary names it the same way.
  if (const std::string summary = dir + "/summary.json"; std::filesystem::exists(summary)) {
    const nlohmann::json doc = parse_json_file(summary);
    if (doc.is_object() && doc.contains("scenario") && doc["scenario"].is_string())
      s.scenario = doc["scenario"].get<std::string>();
  }
  return s;
}

std::string shard_name(std::size_t i, std::size_t n) { return std::to_string(i) + "/" + std::to_string(n); }

}  // namespace

nlohmann::json sweep_shard_manifest(const SweepSpec& spec, const std::string& shard, std::size_t runs) {
  const std::string file =
      spec.source.empty() ? "" : std::filesystem::absolute(spec.source).lexically_normal().string();
  return {
      {"sweep", spec.name}, {"file", file}, {"fingerprint", sweep_fingerprint(spec)}, {"shard", shard}, {"runs", runs}};
}

SweepMergeResult run_sweep_merge_job(const SweepMergeJob& job) {
  if (job.shard_dirs.empty()) throw InputError("sweep merge: give the output folders of the shards");
  std::vector<Shard> shards;
  for (const std::string& dir : job.shard_dirs) shards.push_back(read_shard(dir));
  const Shard& first = shards.front();
  std::map<std::size_t, const Shard*> by_index;
  for (const Shard& s : shards) {
    if (s.fingerprint != first.fingerprint) {
      throw InputError(s.dir + ": a shard of another sweep (fingerprint " + s.fingerprint + "; " + first.dir + " has " +
                       first.fingerprint + ")");
    }
    if (s.count != first.count) {
      throw InputError(s.dir + ": shard " + shard_name(s.index, s.count) + " of a split into " +
                       std::to_string(s.count) + ", " + first.dir + " is of a split into " +
                       std::to_string(first.count));
    }
    if (const auto [it, fresh] = by_index.emplace(s.index, &s); !fresh) {
      throw InputError(s.dir + ": shard " + shard_name(s.index, s.count) + " given twice (also " + it->second->dir +
                       ")");
    }
  }
  std::string missing;
  for (std::size_t i = 0; i < first.count; ++i) {
    if (!by_index.contains(i)) missing += (missing.empty() ? "" : ", ") + shard_name(i, first.count);
  }
  if (!missing.empty()) throw InputError("sweep merge: missing shard " + missing + " (give every shard's folder)");

  const std::string file = job.sweep_file.empty() ? first.file : job.sweep_file;
  if (file.empty()) throw InputError(first.dir + "/shard.json: names no sweep file: give it with `sweep`");
  SweepSpec spec = load_sweep_file(file);
  if (sweep_fingerprint(spec) != first.fingerprint) {
    throw InputError(file + ": not the sweep the shards ran (it or its scenario changed since): fingerprint " +
                     sweep_fingerprint(spec) + ", shards " + first.fingerprint);
  }
  if (!first.scenario.empty()) spec.scenario.source = first.scenario;
  const std::vector<SweepRun> runs = expand_sweep(spec);
  std::vector<nlohmann::json> metrics;
  metrics.reserve(runs.size());
  for (const SweepRun& r : runs) {
    const Shard& s = *by_index.at(r.index % first.count);
    const RunCache cache(s.dir + "/runs", first.fingerprint);
    std::optional<ScoredRun> scored = cache.load(r.index);
    if (!scored) {
      throw InputError(s.dir + ": run " + std::to_string(r.index) + " of shard " + shard_name(s.index, s.count) +
                       " is missing (the shard did not finish: run it again, it resumes)");
    }
    metrics.push_back(scored_run_to_json(*scored));
  }
  // What one process writes: the whole sweep as shard 0/1.
  const std::string whole = "0/1";
  write_file_atomically(job.out + "/runs.csv", sweep_runs_csv(spec, runs, metrics));
  write_file_atomically(job.out + "/summary.json", sweep_summary(spec, whole, runs, metrics).dump(2) + "\n");
  write_file_atomically(job.out + "/shard.json", sweep_shard_manifest(spec, whole, runs.size()).dump(2) + "\n");
  return {shards.size(), runs.size()};
}

}  // namespace magnav::experiments
