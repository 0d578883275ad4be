#include "sim/sweep.hpp"

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_reader.hpp"

namespace magnav::sim {

void set_json_path(nlohmann::json& doc, const std::string& dotted, const nlohmann::json& value) {
  nlohmann::json* cur = &doc;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!cur->is_object()) *cur = nlohmann::json::object();
    if (dot == std::string::npos) {
      (*cur)[key] = value;
      return;
    }
    cur = &(*cur)[key];
    start = dot + 1;
  }
}

SweepSpec load_sweep_file(const std::string& path) {
  SweepSpec spec;
  spec.source = path;
  nlohmann::json doc = parse_json_file(path);
  JsonObject o(doc, path, "");
  spec.name = o.optional_string("name").value_or(std::filesystem::path(path).stem().string());
  o.optional_string("description");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::string sc = o.string("scenario");
  spec.scenario_source = std::filesystem::path(sc).is_absolute() ? sc : (dir / sc).lexically_normal().string();
  spec.scenario = resolve_scenario_file(spec.scenario_source);
  JsonObject seeds = o.object("seeds");
  const auto first = seeds.integer("first", 0, 1LL << 50);
  const auto count = seeds.integer("count", 1, 1000000);
  seeds.finish();
  for (long long i = 0; i < count; ++i) spec.seeds.push_back(static_cast<uint64_t>(first + i));
  if (auto grid = o.optional_object("grid")) {
    for (auto it = doc["grid"].begin(); it != doc["grid"].end(); ++it) {
      JsonArray values = grid->array(it.key());
      if (values.size() == 0) values.fail_here("a grid axis needs at least one value");
      GridAxis axis{it.key(), {}};
      for (const auto& v : it.value()) axis.values.push_back(v);
      spec.grid.push_back(axis);
    }
  }
  if (auto cols = o.optional_array("columns")) {
    for (std::size_t i = 0; i < cols->size(); ++i) {
      const auto& c = doc["columns"][i];
      if (!c.is_string()) cols->fail_here("columns are metric paths (strings)");
      spec.columns.push_back(c.get<std::string>());
    }
  } else {
    spec.columns = {"status", "distance_mm", "overall.rmse_mm", "overall.iae_mm_s", "overall.max_abs_mm",
                    "by_kind.straight.max_abs_mm", "by_kind.turn90.max_abs_mm", "by_kind.light_zone.max_abs_mm",
                    "by_kind.curve.steady_state_mm", "pitch.std_deg", "simulation.max_balance_period_jitter_us"};
  }
  o.finish();
  // Every grid value must make a valid scenario: load each value once, up front.
  for (std::size_t a = 0; a < spec.grid.size(); ++a) {
    for (std::size_t v = 0; v < spec.grid[a].values.size(); ++v) {
      nlohmann::json d = spec.scenario;
      set_json_path(d, spec.grid[a].path, spec.grid[a].values[v]);
      try {
        scenario_from_resolved(d, spec.scenario_source);
      } catch (const InputError& e) {
        throw InputError(path + ": /grid/" + spec.grid[a].path + "/" + std::to_string(v) + ": " + e.what());
      }
    }
  }
  return spec;
}

std::vector<SweepRun> expand_sweep(const SweepSpec& spec) {
  std::size_t points = 1;
  for (const GridAxis& a : spec.grid) points *= a.values.size();
  std::vector<SweepRun> runs;
  runs.reserve(points * spec.seeds.size());
  for (std::size_t p = 0; p < points; ++p) {
    std::vector<nlohmann::json> values;
    std::size_t rest = p;
    // Last axis fastest, like nested loops written in file order.
    values.resize(spec.grid.size());
    for (std::size_t a = spec.grid.size(); a-- > 0;) {
      values[a] = spec.grid[a].values[rest % spec.grid[a].values.size()];
      rest /= spec.grid[a].values.size();
    }
    for (uint64_t seed : spec.seeds) runs.push_back({runs.size(), seed, values});
  }
  return runs;
}

Scenario sweep_scenario(const SweepSpec& spec, const SweepRun& run) {
  nlohmann::json d = spec.scenario;
  for (std::size_t a = 0; a < spec.grid.size(); ++a) set_json_path(d, spec.grid[a].path, run.grid_values[a]);
  d["seed"] = run.seed;
  return scenario_from_resolved(d, spec.scenario_source);
}

std::string sweep_fingerprint(const SweepSpec& spec) {
  nlohmann::json what = {{"scenario", spec.scenario}, {"seeds", spec.seeds}, {"columns", spec.columns}};
  for (const GridAxis& a : spec.grid) what["grid"].push_back({a.path, a.values});
  // FNV-1a over the canonical dump: stable across runs and machines.
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : what.dump()) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

SweepOutcome run_sweep(const SweepSpec& spec, const std::vector<SweepRun>& runs, int jobs, const ScoreFn& score,
                       const ProgressFn& progress, const SweepControl& control) {
  SweepOutcome out;
  out.results.assign(runs.size(), nullptr);
  const std::string fingerprint = sweep_fingerprint(spec);
  auto cache_file = [&](const SweepRun& r) { return control.cache_dir + "/run-" + std::to_string(r.index) + ".json"; };
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!control.cache_dir.empty() && std::filesystem::exists(cache_file(runs[i]))) {
      try {
        nlohmann::json cached = parse_json_file(cache_file(runs[i]));
        if (cached.value("sweep_fingerprint", "") == fingerprint && cached.contains("metrics")) {
          out.results[i] = cached["metrics"];
          ++out.resumed;
          continue;
        }
      } catch (const InputError&) {
        // Unreadable: run it again.
      }
    }
    todo.push_back(i);
  }
  std::atomic<std::size_t> next{0}, done{out.resumed};
  std::mutex mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::size_t k = next++; k < todo.size(); k = next++) {
      if (control.stop && control.stop->load()) return;
      const std::size_t i = todo[k];
      try {
        const Scenario sc = sweep_scenario(spec, runs[i]);
        out.results[i] = score(sc, run_scenario(sc));
        if (!control.cache_dir.empty()) {
          const nlohmann::json cached = {{"sweep_fingerprint", fingerprint}, {"run", runs[i].index}, {"metrics", out.results[i]}};
          write_file_atomically(cache_file(runs[i]), cached.dump() + "\n");
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = todo.size();  // stop handing out work
        return;
      }
      const std::size_t d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(mutex);
        progress(d, runs.size());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < std::max(1, jobs); ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  for (const auto& r : out.results) out.complete = out.complete && !r.is_null();
  return out;
}

}  // namespace magnav::sim
