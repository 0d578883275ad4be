#include "experiments/run_cache.hpp"

#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_reader.hpp"

namespace magnav::experiments {

std::optional<ScoredRun> RunCache::load(std::size_t index) const {
  if (!enabled() || !std::filesystem::exists(file(index))) return std::nullopt;
  try {
    const nlohmann::json cached = parse_json_file(file(index));
    if (cached.value("sweep_fingerprint", "") != fingerprint_ || !cached.contains("metrics")) return std::nullopt;
    return scored_run_from_json(cached["metrics"], file(index));
  } catch (const InputError&) {
    return std::nullopt;  // unreadable: run it again
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

void RunCache::store(std::size_t index, const ScoredRun& run) const {
  if (!enabled()) return;
  const nlohmann::json cached = {
      {"sweep_fingerprint", fingerprint_}, {"run", index}, {"metrics", scored_run_to_json(run)}};
  write_file_atomically(file(index), cached.dump() + "\n");
}

}  // namespace magnav::experiments
