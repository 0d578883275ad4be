#include "experiments/sweep.hpp"

#include <cstdio>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "analysis/metric_registry.hpp"
#include "core/concurrency.hpp"
#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "experiments/run_cache.hpp"
#include "sim/simulator.hpp"

namespace magnav::experiments {

// The run's status, the headline figures (analysis/metric_registry.hpp), the simulation's
// worst balance-period jitter.
const std::vector<std::string>& default_sweep_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = {"status"};
    for (const MetricInfo& m : headline_metrics()) c.emplace_back(m.path);
    c.emplace_back(metric_path(Metric::balance_jitter_us));
    return c;
  }();
  return columns;
}

namespace {

// The value's place in the sweep file, for errors.
sim::ValueSource grid_value_source(const std::string& source, const GridAxis& axis, std::size_t v) {
  return {source, "/grid/" + axis.path + "/" + std::to_string(v)};
}

// A scenario edit, its consequences (compile_scenario) reported at the value's place.
void set_checked(sim::ScenarioSpec& sc, const std::string& path, const nlohmann::json& value,
                 const sim::ValueSource& where) {
  sim::set_scenario_value(sc, path, value, where);
}
sim::Scenario compiled_at(const sim::ScenarioSpec& sc, const sim::ValueSource& where) {
  try {
    return sim::compile_scenario(sc);
  } catch (const InputError& e) {
    throw InputError(where.file + ": " + where.json_path + ": " + e.what());
  }
}

}  // namespace

SweepSpec make_sweep(std::string name, sim::ScenarioSpec scenario, std::vector<uint64_t> seeds,
                     std::vector<GridAxis> grid, const std::string& source) {
  SweepSpec spec;
  spec.name = std::move(name);
  spec.source = source;
  spec.scenario = std::move(scenario);
  spec.seeds = std::move(seeds);
  spec.grid = std::move(grid);
  // Every value on its own first, so that an error names the value, then every point.
  for (const GridAxis& axis : spec.grid) {
    for (std::size_t v = 0; v < axis.values.size(); ++v) {
      sim::ScenarioSpec trial = spec.scenario;
      set_checked(trial, axis.path, axis.values[v], grid_value_source(source, axis, v));
      compiled_at(trial, grid_value_source(source, axis, v));
    }
  }
  std::size_t points = 1;
  for (const GridAxis& a : spec.grid) points *= a.values.size();
  spec.points.reserve(points);
  for (std::size_t p = 0; p < points; ++p) {
    sim::ScenarioSpec sc = spec.scenario;
    sim::ValueSource last{source, ""};
    std::size_t rest = p;
    std::vector<std::size_t> index(spec.grid.size());
    for (std::size_t a = spec.grid.size(); a-- > 0;) {
      index[a] = rest % spec.grid[a].values.size();
      rest /= spec.grid[a].values.size();
    }
    for (std::size_t a = 0; a < spec.grid.size(); ++a) {
      const GridAxis& axis = spec.grid[a];
      last = grid_value_source(source, axis, index[a]);
      set_checked(sc, axis.path, axis.values[index[a]], last);
    }
    spec.points.push_back(compiled_at(sc, last));
  }
  return spec;
}

SweepSpec load_sweep_file(const std::string& path) {
  nlohmann::json doc = parse_json_file(path);
  JsonObject o(doc, path, "");
  const std::string name = o.optional_string("name").value_or(std::filesystem::path(path).stem().string());
  o.optional_string("description");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const std::string sc = o.string("scenario");
  const std::string scenario_file =
      std::filesystem::path(sc).is_absolute() ? sc : (dir / sc).lexically_normal().string();
  JsonObject seeds_obj = o.object("seeds");
  const auto first = seeds_obj.integer("first", 0, 1LL << 50);
  const auto count = seeds_obj.integer("count", 1, 1000000);
  seeds_obj.finish();
  std::vector<uint64_t> seeds;
  for (long long i = 0; i < count; ++i) seeds.push_back(static_cast<uint64_t>(first + i));
  std::vector<GridAxis> grid;
  if (auto g = o.optional_object("grid")) {
    for (auto it = doc["grid"].begin(); it != doc["grid"].end(); ++it) {
      JsonArray values = g->array(it.key());
      if (values.size() == 0) values.fail_here("a grid axis needs at least one value");
      GridAxis axis{it.key(), {}};
      for (const auto& v : it.value()) axis.values.push_back(v);
      grid.push_back(axis);
    }
  }
  std::vector<std::string> columns = default_sweep_columns();
  if (auto cols = o.optional_array("columns")) {
    columns.clear();
    for (std::size_t i = 0; i < cols->size(); ++i) {
      const auto& c = doc["columns"][i];
      if (!c.is_string()) cols->fail_here("columns are metric paths (strings)");
      columns.push_back(c.get<std::string>());
    }
  }
  o.finish();
  SweepSpec spec =
      make_sweep(name, sim::load_scenario_spec_file(scenario_file), std::move(seeds), std::move(grid), path);
  spec.columns = std::move(columns);
  return spec;
}

std::vector<SweepRun> expand_sweep(const SweepSpec& spec) {
  std::vector<SweepRun> runs;
  runs.reserve(spec.points.size() * spec.seeds.size());
  for (std::size_t p = 0; p < spec.points.size(); ++p) {
    std::vector<nlohmann::json> values(spec.grid.size());
    std::size_t rest = p;
    // Last axis fastest, like nested loops written in file order.
    for (std::size_t a = spec.grid.size(); a-- > 0;) {
      values[a] = spec.grid[a].values[rest % spec.grid[a].values.size()];
      rest /= spec.grid[a].values.size();
    }
    for (uint64_t seed : spec.seeds) runs.push_back({runs.size(), seed, p, values});
  }
  return runs;
}

sim::Scenario sweep_scenario(const SweepSpec& spec, const SweepRun& run) {
  sim::Scenario sc = spec.points[run.point];
  sc.spec.seed = run.seed;
  return sc;
}

std::string sweep_fingerprint(const SweepSpec& spec) {
  // What runs, not where the files lie: the track's layout is in, its path is not, so the
  // same sweep has the same fingerprint in any checkout (and on every node of a cluster).
  nlohmann::json scenario = sim::scenario_to_json(spec.scenario);
  scenario.erase("track");
  nlohmann::json what = {{"scenario", scenario}, {"seeds", spec.seeds}, {"columns", spec.columns}};
  for (const GridAxis& a : spec.grid) what["grid"].push_back({a.path, a.values});
  // FNV-1a over the canonical dump: stable across runs and machines.
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : what.dump()) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

SweepOutcome run_sweep(const SweepSpec& spec, const std::vector<SweepRun>& runs, int jobs, const ProgressFn& progress,
                       const SweepControl& control) {
  SweepOutcome out;
  out.results.resize(runs.size());
  if (!control.also_scored_with.empty() && !control.cache_dir.empty()) {
    throw std::logic_error("run_sweep: runs read back from a cache cannot be scored again (also_scored_with)");
  }
  out.also_scored.resize(control.also_scored_with.empty() ? 0 : runs.size());
  const RunCache cache(control.cache_dir, sweep_fingerprint(spec));
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if ((out.results[k] = cache.load(runs[k].index))) {
      ++out.resumed;
    } else {
      todo.push_back(k);
    }
  }
  std::mutex mutex;
  std::size_t done = out.resumed;
  parallel_for(
      todo.size(), jobs,
      [&](std::size_t t) {
        const std::size_t k = todo[t];
        const sim::Scenario sc = sweep_scenario(spec, runs[k]);
        const sim::RunResult run = sim::run_scenario(sc);
        AlignedRun aligned;
        ScoredRun scored = score_run(run, sc, "(in memory)", control.also_scored_with.empty() ? nullptr : &aligned);
        cache.store(runs[k].index, scored);
        for (const RegionRule& rule : control.also_scored_with) {
          out.also_scored[k].push_back(metrics_along_rule(aligned, run, sc, rule));  // its own slot: no lock
        }
        std::lock_guard<std::mutex> lock(mutex);
        out.results[k] = std::move(scored);
        if (progress) progress(++done, runs.size());
      },
      control.stop);
  for (const auto& r : out.results) out.complete = out.complete && r.has_value();
  return out;
}

}  // namespace magnav::experiments
