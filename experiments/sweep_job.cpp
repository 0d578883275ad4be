#include "experiments/sweep_job.hpp"

#include <map>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json_path.hpp"
#include "core/telemetry.hpp"
#include "experiments/sweep_merge.hpp"

namespace magnav::experiments {

namespace {

std::string csv_cell(const nlohmann::json* v) {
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

nlohmann::json grid_of(const SweepSpec& spec, const SweepRun& r) {
  nlohmann::json grid = nlohmann::json::object();
  for (std::size_t g = 0; g < spec.grid.size(); ++g) grid[spec.grid[g].path] = r.grid_values[g];
  return grid;
}

}  // namespace

std::pair<std::size_t, std::size_t> parse_shard(const std::string& s) {
  const auto slash = s.find('/');
  std::size_t i = 0, n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument(s);
    i = std::stoul(s.substr(0, slash));
    n = std::stoul(s.substr(slash + 1));
  } catch (const std::exception&) {
    throw InputError("`shard`: expected i/n such as 0/4, got \"" + s + "\"");
  }
  if (n == 0 || i >= n) throw InputError("`shard`: need 0 <= i < n, got \"" + s + "\"");
  return {i, n};
}

std::string sweep_runs_csv(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                           const std::vector<nlohmann::json>& metrics) {
  std::string csv = "run,seed";
  for (const auto& ax : spec.grid) csv += "," + ax.path;
  for (const auto& c : spec.columns) csv += "," + c;
  csv += "\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    csv += std::to_string(runs[k].index) + "," + std::to_string(runs[k].seed);
    for (const nlohmann::json& v : runs[k].grid_values) csv += "," + csv_cell(&v);
    for (const auto& c : spec.columns) csv += "," + csv_cell(json_at(metrics[k], c));
    csv += "\n";
  }
  return csv;
}

nlohmann::json sweep_summary(const SweepSpec& spec, const std::string& shard, const std::vector<SweepRun>& runs,
                             const std::vector<nlohmann::json>& metrics) {
  // Per grid point, in the order points first appear: runs, status counts, column sums.
  struct Point {
    nlohmann::json grid;
    int runs = 0;
    nlohmann::json status = nlohmann::json::object(), sum = nlohmann::json::object(), count = nlohmann::json::object();
  };
  std::map<std::string, Point> points;
  std::vector<std::string> order;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const nlohmann::json grid = grid_of(spec, runs[k]);
    const std::string key = grid.dump();
    if (!points.contains(key)) {
      order.push_back(key);
      points[key].grid = grid;
    }
    Point& p = points[key];
    ++p.runs;
    const std::string status = metrics[k]["status"].get<std::string>();
    p.status[status] = p.status.value(status, 0) + 1;
    for (const auto& c : spec.columns) {
      const nlohmann::json* v = json_at(metrics[k], c);
      if (v && v->is_number()) {
        p.sum[c] = p.sum.value(c, 0.0) + v->get<double>();
        p.count[c] = p.count.value(c, 0) + 1;
      }
    }
  }
  nlohmann::json summary = {{"sweep", spec.name},
                            {"scenario", spec.scenario.source},
                            {"shard", shard},
                            {"runs", runs.size()},
                            {"points", nlohmann::json::array()}};
  for (const std::string& key : order) {
    const Point& p = points[key];
    nlohmann::json out = {{"grid", p.grid}, {"runs", p.runs}, {"status", p.status}};
    out["completion_rate"] = p.status.value(run_status_name(RunStatus::completed), 0) / static_cast<double>(p.runs);
    nlohmann::json mean = nlohmann::json::object();
    for (auto& [c, sum] : p.sum.items()) mean[c] = sum.get<double>() / p.count[c].get<double>();
    out["mean"] = mean;
    summary["points"].push_back(out);
  }
  return summary;
}

SweepJobResult run_sweep_job(const SweepJob& job, const std::atomic<bool>* stop,
                             const std::function<void(const std::string&)>& log) {
  const auto [shard, shards] = parse_shard(job.shard);
  const SweepSpec spec = load_sweep_file(job.file);
  std::vector<SweepRun> runs;
  const std::vector<SweepRun> all = expand_sweep(spec);
  for (const auto& r : all) {
    if (r.index % shards == shard) runs.push_back(r);
  }
  log(format("sweep %s: %zu runs (shard %zu/%zu of %zu), %d jobs", spec.name.c_str(), runs.size(), shard, shards,
             all.size(), job.jobs));
  std::size_t last_pct = 101;
  SweepControl control;
  control.cache_dir = job.out + "/runs";
  control.stop = stop;
  const SweepOutcome outcome = run_sweep(
      spec, runs, job.jobs,
      [&](std::size_t done, std::size_t total) {
        const std::size_t pct = done * 100 / total;
        if (pct / 10 != last_pct / 10 || done == total) {
          log(format("sweep: %zu/%zu runs", done, total));
          last_pct = pct;
        }
      },
      control);
  SweepJobResult r;
  r.runs = runs.size();
  r.resumed = outcome.resumed;
  r.cache_dir = control.cache_dir;
  r.complete = outcome.complete;
  for (const auto& res : outcome.results) r.kept += res.has_value();
  if (!r.complete) return r;
  std::vector<nlohmann::json> metrics;
  for (const auto& res : outcome.results) metrics.push_back(scored_run_to_json(*res));
  const nlohmann::json summary = sweep_summary(spec, job.shard, runs, metrics);
  for (const auto& p : summary["points"]) {
    r.point_lines.push_back(format("%s: %d runs, completion %.0f %%",
                                   spec.grid.empty() ? "all runs" : p["grid"].dump().c_str(), p["runs"].get<int>(),
                                   100.0 * p["completion_rate"].get<double>()));
  }
  write_file_atomically(job.out + "/runs.csv", sweep_runs_csv(spec, runs, metrics));
  write_file_atomically(job.out + "/summary.json", summary.dump(2) + "\n");
  // Last: a shard.json says the folder is complete (sweep merge reads it).
  write_file_atomically(job.out + "/shard.json", sweep_shard_manifest(spec, job.shard, runs.size()).dump(2) + "\n");
  return r;
}

}  // namespace magnav::experiments
