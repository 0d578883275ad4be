// A sweep's resume cache: each finished run as DIR/run-<index>.json (written atomically,
// with the sweep's fingerprint), read back instead of being run again, so that a stopped
// sweep resumes. A file of another sweep, or one that does not read, is ignored.
#pragma once

#include <optional>
#include <string>

#include "experiments/scoring.hpp"

namespace magnav::experiments {

class RunCache {
 public:
  // An empty dir: no cache.
  RunCache(std::string dir, std::string fingerprint) : dir_(std::move(dir)), fingerprint_(std::move(fingerprint)) {}
  bool enabled() const { return !dir_.empty(); }
  std::optional<ScoredRun> load(std::size_t index) const;
  void store(std::size_t index, const ScoredRun& run) const;
  const std::string& dir() const { return dir_; }

 private:
  std::string file(std::size_t index) const { return dir_ + "/run-" + std::to_string(index) + ".json"; }
  std::string dir_, fingerprint_;
};

}  // namespace magnav::experiments
