// magnav sweep SWEEP.json --jobs N [--shard i/n] [--out DIR]: seeds x grid on a thread
// pool; runs.csv (one row per run) and summary.json (per grid point).
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "apps/magnav/commands.hpp"
#include "apps/magnav/run_scoring.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/telemetry.hpp"
#include "sim/sweep.hpp"

namespace magnav::cli {

namespace {

// Set by SIGTERM/SIGINT: the sweep stops handing out runs and keeps what it finished.
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

struct SweepArgs {
  std::string file;
  int jobs = 1;
  std::string shard = "0/1";
  std::string out = "out/sweep";
};

std::pair<std::size_t, std::size_t> parse_shard(const std::string& s) {
  const auto slash = s.find('/');
  std::size_t i = 0, n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument(s);
    i = std::stoul(s.substr(0, slash));
    n = std::stoul(s.substr(slash + 1));
  } catch (const std::exception&) {
    throw InputError("--shard: expected i/n such as 0/4, got \"" + s + "\"");
  }
  if (n == 0 || i >= n) throw InputError("--shard: need 0 <= i < n, got \"" + s + "\"");
  return {i, n};
}

std::string cell(const nlohmann::json* v) {
  if (!v || v->is_null()) return "";
  if (v->is_string()) return v->get<std::string>();
  if (v->is_number()) {
    std::string s;
    append_csv_number(s, v->get<double>());
    return s;
  }
  // Arrays and objects hold commas: quote them (RFC 4180) so the row keeps its columns.
  std::string quoted = "\"";
  for (char ch : v->dump()) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

int run_sweep_command(const SweepArgs& a) {
  const auto [shard, shards] = parse_shard(a.shard);
  sim::SweepSpec spec = sim::load_sweep_file(a.file);
  std::vector<sim::SweepRun> all = sim::expand_sweep(spec), runs;
  for (const auto& r : all) {
    if (r.index % shards == shard) runs.push_back(r);
  }
  std::fprintf(stderr, "sweep %s: %zu runs (shard %zu/%zu of %zu), %d jobs\n", spec.name.c_str(), runs.size(), shard,
               shards, all.size(), a.jobs);
  std::size_t last_pct = 101;
  g_stop = false;
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGINT, on_stop_signal);
  sim::SweepControl control;
  control.cache_dir = a.out + "/runs";
  control.stop = &g_stop;
  sim::SweepOutcome outcome = sim::run_sweep(
      spec, runs, a.jobs,
      [](const sim::Scenario& sc, const sim::RunResult& run) { return score_run(run, sc, "(in memory)").metrics; },
      [&](std::size_t done, std::size_t total) {
        const std::size_t pct = done * 100 / total;
        if (pct / 10 != last_pct / 10 || done == total) {
          std::fprintf(stderr, "sweep: %zu/%zu runs\n", done, total);
          last_pct = pct;
        }
      },
      control);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
  if (outcome.resumed > 0) std::fprintf(stderr, "sweep: resumed %zu runs already in %s\n", outcome.resumed, control.cache_dir.c_str());
  if (!outcome.complete) {
    std::size_t kept = 0;
    for (const auto& r : outcome.results) kept += !r.is_null();
    std::fprintf(stderr, "sweep: stopped with %zu of %zu runs done (kept in %s); run again to resume\n", kept, runs.size(),
                 control.cache_dir.c_str());
    return 143;
  }
  const std::vector<nlohmann::json>& results = outcome.results;

  std::string csv = "run,seed";
  for (const auto& ax : spec.grid) csv += "," + ax.path;
  for (const auto& c : spec.columns) csv += "," + c;
  csv += "\n";
  // Summary per grid point: run count, status counts, mean of each numeric column.
  std::map<std::string, nlohmann::json> points;
  std::vector<std::string> order;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    csv += std::to_string(r.index) + "," + std::to_string(r.seed);
    nlohmann::json grid = nlohmann::json::object();
    for (std::size_t g = 0; g < spec.grid.size(); ++g) {
      csv += "," + cell(&r.grid_values[g]);
      grid[spec.grid[g].path] = r.grid_values[g];
    }
    const std::string key = grid.dump();
    if (!points.contains(key)) {
      order.push_back(key);
      points[key] = {{"grid", grid}, {"runs", 0}, {"status", nlohmann::json::object()}, {"sum", nlohmann::json::object()},
                     {"count", nlohmann::json::object()}};
    }
    nlohmann::json& p = points[key];
    p["runs"] = p["runs"].get<int>() + 1;
    const std::string status = results[k]["status"].get<std::string>();
    p["status"][status] = p["status"].value(status, 0) + 1;
    for (const auto& c : spec.columns) {
      const nlohmann::json* v = json_at(results[k], c);
      csv += "," + cell(v);
      if (v && v->is_number()) {
        p["sum"][c] = p["sum"].value(c, 0.0) + v->get<double>();
        p["count"][c] = p["count"].value(c, 0) + 1;
      }
    }
    csv += "\n";
  }
  nlohmann::json summary = {{"sweep", spec.name}, {"scenario", spec.scenario_source}, {"shard", a.shard},
                            {"runs", runs.size()}, {"points", nlohmann::json::array()}};
  for (const std::string& key : order) {
    nlohmann::json& p = points[key];
    nlohmann::json out = {{"grid", p["grid"]}, {"runs", p["runs"]}, {"status", p["status"]}};
    out["completion_rate"] = p["status"].value("completed", 0) / p["runs"].get<double>();
    nlohmann::json mean = nlohmann::json::object();
    for (auto& [c, sum] : p["sum"].items()) mean[c] = sum.get<double>() / p["count"][c].get<double>();
    out["mean"] = mean;
    summary["points"].push_back(out);
    std::printf("%s: %d runs, completion %.0f %%\n", spec.grid.empty() ? "all runs" : p["grid"].dump().c_str(), p["runs"].get<int>(),
                100.0 * out["completion_rate"].get<double>());
  }
  write_file_atomically(a.out + "/runs.csv", csv);
  write_file_atomically(a.out + "/summary.json", summary.dump(2) + "\n");
  std::fprintf(stderr, "sweep: wrote %s\n", a.out.c_str());
  return 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* c = app.add_subcommand("sweep", "Seeds x parameter grid in parallel: runs.csv and summary.json");
  c->add_option("SWEEP", a->file, "sweep JSON file")->required();
  c->add_option("--jobs,-j", a->jobs, "worker threads")->check(CLI::Range(1, 256))->capture_default_str();
  c->add_option("--shard", a->shard, "run only runs with index % n == i (i/n)")->capture_default_str();
  c->add_option("--out", a->out, "output folder")->capture_default_str();
  c->callback([&action, a] { action = [a] { return run_sweep_command(*a); }; });
}

}  // namespace magnav::cli
