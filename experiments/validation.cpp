#include "experiments/validation.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/concurrency.hpp"
#include "core/error.hpp"
#include "core/json_path.hpp"
#include "core/region_rule.hpp"
#include "core/stats.hpp"
#include "experiments/scoring.hpp"
#include "experiments/sweep.hpp"
#include "sim/simulator.hpp"

namespace magnav::experiments {

namespace {

// Seeds of the three designs, apart so that no two runs share one by accident.
constexpr uint64_t kSampleSeed0 = 1, kMorrisSeed0 = 1000001, kNoiseSeed0 = 2000001;

// The column's scenario with every sampled parameter at its place in the prior.
sim::Scenario at_unit_point(const sim::ScenarioSpec& base, const ValidationSpec& spec, const std::vector<double>& u) {
  sim::ScenarioSpec sc = base;
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const ValidationParameter& p = spec.parameters[k];
    sim::set_scenario_value(sc, p.path, p.lo + u[k] * (p.hi - p.lo), {spec.source, "/parameters/" + std::to_string(k)});
  }
  return sim::compile_scenario(sc);
}

// A cell's value in one run's metrics (its figure read by the reading resolved from its
// path); a status cell is 1 when the run ended as the paper's did (and, when the cell says
// so, inside a region of its kind), else 0.
std::optional<double> cell_value(const RunMetrics& m, const ValidationCell& c, Channel channel, const Track& track) {
  if (c.completed_runs_only && m.status != RunStatus::completed) return std::nullopt;
  if (!c.paper.status.empty()) {
    if (run_status_name(m.status) != c.paper.status) return 0.0;
    if (c.status_in_kind.empty()) return 1.0;
    for (const TrackRegion& r : track.regions) {
      if (region_kind_name(r.kind) == c.status_in_kind && region_holds(r, m.distance_mm, track.length_mm)) return 1.0;
    }
    return 0.0;
  }
  const std::optional<double> v = (*c.figure_on(channel))(m);
  if (!v) return std::nullopt;
  double x = *v;
  if (const auto& divisor = c.divisor_on(channel)) {
    const std::optional<double> d = (*divisor)(m);
    if (!d || *d == 0.0) return std::nullopt;
    x /= *d;
  }
  return c.absolute ? std::fabs(x) : x;
}

CellBand band_of(const std::vector<std::optional<double>>& values, bool share) {
  std::vector<double> v;
  CellBand b;
  for (const auto& x : values) {
    if (x) {
      v.push_back(*x);
    } else {
      ++b.missing;
    }
  }
  b.runs = v.size();
  b.median = quantile_of(v, 0.5);
  b.p05 = quantile_of(v, 0.05);
  b.p95 = quantile_of(v, 0.95);
  if (share && !v.empty()) {
    double sum = 0;
    for (double x : v) sum += x;
    b.share = sum / static_cast<double>(v.size());
  }
  return b;
}

std::string verdict_of(const ValidationCell& c, const CellBand& b) {
  if (b.runs == 0) return "no runs gave a value";
  if (!b.measurable()) {
    return "not measurable: " + std::to_string(b.missing) + " of " + std::to_string(b.runs + b.missing) +
           " sets give no value (the event runs past its window, or the run ended before it)";
  }
  if (c.paper.none) return "the paper gives no value";
  if (!c.paper.status.empty()) {
    if (*b.share >= 0.95) return "as the paper";
    if (*b.share <= 0.05) return "unlike the paper";
    return "as the paper in part of the sets";
  }
  if (c.paper.upper_bound) {
    if (b.p95 < *c.paper.upper_bound) return "below the bound";
    if (b.median < *c.paper.upper_bound) return "mostly below the bound";
    return "above the bound";
  }
  if (c.paper.lower_bound) {
    if (b.p05 > *c.paper.lower_bound) return "above the bound";
    if (b.median > *c.paper.lower_bound) return "mostly above the bound";
    return "below the bound";
  }
  const double p = *c.paper.value;
  if (p < b.p05) return "model above the paper";
  if (p > b.p95) return "model below the paper";
  return "inside the band";
}

// The sets' values where keep[i] holds.
std::vector<std::optional<double>> kept(const std::vector<std::optional<double>>& v, const std::vector<bool>& keep) {
  std::vector<std::optional<double>> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (keep[i]) out.push_back(v[i]);
  }
  return out;
}

// Where a set's value lies in a parameter's prior: 0 at its low end, 1 at its high end.
double place_in_prior(const ValidationParameter& p, double x) { return (x - p.lo) / (p.hi - p.lo); }

// A band wider than ±30 % of its median, and what makes it so (CellResult::wide and after):
// the cell over the sets that ended as the paper's; over the middle third of the prior that
// moves it most (its Morris mu*, when screened); and the parameter its upper tail, the sets
// above the 90th percentile, has farthest from its prior's middle.
void explain_if_wide(CellResult& res, const std::vector<std::optional<double>>& v, bool share,
                     const std::optional<std::vector<bool>>& ended_as_paper, const ValidationSpec& spec,
                     const std::vector<std::vector<double>>& sample_values) {
  res.wide = band_is_wide(res.band);
  if (!res.wide) return;
  const std::size_t n = v.size(), k = spec.parameters.size();
  if (ended_as_paper) res.ended_as_paper = band_of(kept(v, *ended_as_paper), share);
  if (!res.sensitivity.empty()) {
    std::size_t top = 0;
    for (std::size_t q = 1; q < k; ++q) top = res.sensitivity[q].mu_star > res.sensitivity[top].mu_star ? q : top;
    std::vector<bool> middle(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = place_in_prior(spec.parameters[top], sample_values[i][top]);
      middle[i] = u >= 1.0 / 3.0 && u < 2.0 / 3.0;
    }
    res.dominant = top;
    res.dominant_middle = band_of(kept(v, middle), share);
  }
  std::vector<double> values;
  for (const auto& y : v) {
    if (y) values.push_back(*y);
  }
  const double p90 = quantile_of(values, 0.9);
  std::vector<double> place(k, 0.0);
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!v[i] || *v[i] < p90) continue;
    ++count;
    for (std::size_t q = 0; q < k; ++q) place[q] += place_in_prior(spec.parameters[q], sample_values[i][q]);
  }
  if (count == 0) return;
  std::size_t top = 0;
  for (std::size_t q = 0; q < k; ++q) {
    place[q] /= static_cast<double>(count);
    if (std::fabs(place[q] - 0.5) > std::fabs(place[top] - 0.5)) top = q;
  }
  res.tail_parameter = top;
  res.tail_place = place[top];
}

}  // namespace

bool paper_inside(const ValidationCell& c, const CellBand& b) {
  if (b.runs == 0 || !b.measurable() || c.paper.none) return false;
  if (!c.paper.status.empty()) return b.share && *b.share >= 0.95;
  if (c.paper.upper_bound) return b.median < *c.paper.upper_bound;
  if (c.paper.lower_bound) return b.median > *c.paper.lower_bound;
  return *c.paper.value >= b.p05 && *c.paper.value <= b.p95;
}

bool band_is_wide(const CellBand& b) {
  if (b.runs == 0 || b.share || !(std::fabs(b.median) > 0.0)) return false;
  const double m = std::fabs(b.median);
  return b.median - b.p05 > 0.3 * m || b.p95 - b.median > 0.3 * m;
}

std::vector<sim::Scenario> variant_scenarios(const ValidationSpec& spec, const std::vector<ValidationColumn>& columns,
                                             const Hypothesis* variant) {
  std::vector<sim::Scenario> base;
  for (const ValidationColumn& c : columns) {
    sim::ScenarioSpec sc = sim::load_scenario_spec_file(c.scenario);
    if (variant && variant->applies_to(c.key)) {
      for (const auto& [path, value] : variant->patch)
        sim::set_scenario_value(sc, path, value, {spec.source, "/hypotheses/" + variant->name + "/patch/" + path});
    }
    base.push_back(sim::compile_scenario(sc));
  }
  return base;
}

namespace {

// Each provenance parameter's value in the model run: one value, or one per column where
// the columns hold it differently.
std::vector<std::string> provenance_values(const ValidationSpec& spec, const std::vector<ValidationColumn>& columns,
                                           const std::vector<sim::Scenario>& base) {
  std::vector<std::string> out;
  for (const ParameterSource& p : spec.provenance.parameters) {
    nlohmann::json by_column = nlohmann::json::object();
    bool same = true;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      by_column[columns[c].key] = *sim::scenario_value(base[c].spec, p.path);
      same = same && by_column[columns[c].key] == by_column[columns.front().key];
    }
    out.push_back((same ? by_column[columns.front().key] : by_column).dump());
  }
  return out;
}

// The designs run for each column: n Latin-hypercube sets, then r Morris trajectories of
// k + 1 points and a seed-only step each (per_column runs a column, in that order).
struct Designs {
  std::size_t n = 0, r = 0, k = 0;
  std::vector<std::vector<double>> lhs;  // unit cube
  std::vector<MorrisTrajectory> morris;
  std::size_t per_column() const { return n + r * (k + 2); }
};

// Every run of every design for every column, through the sweep engine (point p is run
// p), each scored: the cells read its metrics; and each scored again along every rule of
// `cell_rules` (the landmarks' own windows), [run][rule].
struct DesignRuns {
  std::vector<RunMetrics> metrics;
  std::vector<std::vector<RunMetrics>> along_rules;
};
DesignRuns run_designs(const ValidationSpec& spec, const std::vector<sim::Scenario>& base, const Designs& d, int jobs,
                       const std::vector<RegionRule>& cell_rules, const ValidationProgress& progress) {
  SweepSpec sweep;
  sweep.name = spec.name;
  sweep.source = spec.source;
  sweep.scenario = base.front().spec;
  std::vector<SweepRun> runs;
  const auto add = [&](const sim::Scenario& sc, uint64_t seed) {
    sweep.points.push_back(sc);
    runs.push_back({runs.size(), seed, runs.size(), {}});
  };
  for (const sim::Scenario& column : base) {
    for (std::size_t i = 0; i < d.n; ++i) add(at_unit_point(column.spec, spec, d.lhs[i]), kSampleSeed0 + i);
    for (std::size_t t = 0; t < d.r; ++t) {
      for (const auto& x : d.morris[t].points) add(at_unit_point(column.spec, spec, x), kMorrisSeed0 + t);
      add(at_unit_point(column.spec, spec, d.morris[t].points.front()), kNoiseSeed0 + t);
    }
  }
  SweepControl control;
  control.also_scored_with = cell_rules;
  SweepOutcome done = run_sweep(
      sweep, runs, jobs,
      [&](std::size_t i, std::size_t total) {
        if (progress) progress("samples", i, total);
      },
      control);
  DesignRuns out;
  out.metrics.resize(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) out.metrics[i] = std::move(done.results[i]->metrics);
  out.along_rules = std::move(done.also_scored);
  return out;
}

// The nominal parameters over the alternative seeds, each run scored under the declared
// windows, every alternative rule, then every landmark's own: (column, seed, rule) at
// (c * seeds + s) * rules + w.
std::vector<RunMetrics> run_alternatives(const ValidationSpec& spec, const std::vector<sim::Scenario>& base,
                                         std::size_t seeds, int jobs, const std::vector<RegionRule>& cell_rules,
                                         const ValidationProgress& progress) {
  const std::size_t rules = spec.windows.size() + 1 + cell_rules.size();
  std::vector<RunMetrics> alt(base.size() * seeds * rules);
  std::mutex mutex;
  std::size_t alt_done = 0;
  parallel_for(base.size() * seeds, jobs, [&](std::size_t job) {
    const std::size_t c = job / seeds, s = job % seeds;
    sim::Scenario sc = base[c];
    sc.spec.seed = kSampleSeed0 + s;
    const sim::RunResult run = sim::run_scenario(sc);
    AlignedRun aligned;
    alt[job * rules] = score_run(run, sc, "(in memory)", &aligned).metrics;
    for (std::size_t w = 0; w < spec.windows.size(); ++w)
      alt[job * rules + 1 + w] = metrics_along_rule(aligned, run, sc, spec.windows[w].rule);
    for (std::size_t w = 0; w < cell_rules.size(); ++w) {
      alt[job * rules + 1 + spec.windows.size() + w] = metrics_along_rule(aligned, run, sc, cell_rules[w]);
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (progress) progress("alternatives", ++alt_done, base.size() * seeds);
  });
  return alt;
}

// Per column, which sets' runs ended as the paper's did: its first status cell says how.
std::vector<std::optional<std::vector<bool>>> ended_as_paper(const ValidationSpec& spec,
                                                             const std::vector<ValidationColumn>& columns,
                                                             const std::vector<sim::Scenario>& base, const Designs& d,
                                                             const std::vector<RunMetrics>& metrics) {
  std::vector<std::optional<std::vector<bool>>> out(columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c) {
    for (const ValidationCell& cell : spec.cells) {
      if (cell.column != columns[c].key || cell.paper.status.empty()) continue;
      std::vector<bool> keep(d.n);
      for (std::size_t i = 0; i < d.n; ++i)
        keep[i] = cell_value(metrics[c * d.per_column() + i], cell, columns[c].channel, base[c].track) == 1.0;
      out[c] = keep;
      break;
    }
  }
  return out;
}

std::size_t column_index(const ValidationSpec& spec, const std::vector<ValidationColumn>& columns,
                         const ValidationCell& cell) {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].key == cell.column) return c;
  }
  throw InputError(spec.source + ": no column " + cell.column);
}

}  // namespace

ValidationResult run_validation(const ValidationSpec& spec, const std::vector<ValidationColumn>& columns,
                                std::size_t samples, std::size_t trajectories, int jobs,
                                const ValidationProgress& progress, const Hypothesis* variant, bool bands_only) {
  Designs d;
  d.n = samples ? samples : spec.samples;
  d.r = bands_only ? 0 : trajectories ? trajectories : spec.morris_trajectories;
  d.k = spec.parameters.size();
  const std::size_t n = d.n, r = d.r, k = d.k, per_column = d.per_column();
  ValidationResult out;
  out.columns = columns;
  out.morris_trajectories = r;
  const std::vector<sim::Scenario> base = variant_scenarios(spec, columns, variant);
  for (const ValidationParameter& p : spec.parameters)
    out.nominal.push_back(sim::scenario_value(base.front().spec, p.path)->get<double>());
  out.provenance_values = provenance_values(spec, columns, base);

  d.lhs = latin_hypercube(n, k, sim::Rng(spec.seed).fork(1));
  if (r) d.morris = morris_trajectories(r, k, spec.morris_levels, sim::Rng(spec.seed).fork(2));
  for (const auto& u : d.lhs) {
    std::vector<double> v(k);
    for (std::size_t f = 0; f < k; ++f)
      v[f] = spec.parameters[f].lo + u[f] * (spec.parameters[f].hi - spec.parameters[f].lo);
    out.sample_values.push_back(v);
  }
  // The landmarks' own windows, each once: cell ci reads rule_of[ci] (-1: the declared ones).
  std::vector<RegionRule> cell_rules;
  std::vector<int> rule_of(spec.cells.size(), -1);
  for (std::size_t ci = 0; ci < spec.cells.size(); ++ci) {
    if (!spec.cells[ci].window) continue;
    const auto at = std::find(cell_rules.begin(), cell_rules.end(), *spec.cells[ci].window);
    rule_of[ci] = static_cast<int>(at - cell_rules.begin());
    if (at == cell_rules.end()) cell_rules.push_back(*spec.cells[ci].window);
  }
  const DesignRuns design = run_designs(spec, base, d, jobs, cell_rules, progress);
  const std::vector<RunMetrics>& metrics = design.metrics;
  out.runs = metrics.size();
  const std::size_t s_alt = bands_only ? 0 : spec.alternative_seeds,
                    rules = spec.windows.size() + 1 + cell_rules.size();
  const std::vector<RunMetrics> alt = run_alternatives(spec, base, s_alt, jobs, cell_rules, progress);
  const auto as_paper = ended_as_paper(spec, columns, base, d, metrics);

  // Each cell: its band over the sets (and on the other channel), the nominal parameters
  // under each window rule, its Morris sensitivity and seed noise, and why a wide band is.
  out.sample_cells.assign(n, std::vector<std::optional<double>>(spec.cells.size()));
  for (std::size_t ci = 0; ci < spec.cells.size(); ++ci) {
    const ValidationCell& cell = spec.cells[ci];
    const std::size_t c = column_index(spec, columns, cell);
    const Channel channel = columns[c].channel;
    const auto value = [&](const RunMetrics& m, Channel on) { return cell_value(m, cell, on, base[c].track); };
    // Run i's metrics as this cell reads them: along its own window where it has one.
    const auto run_metrics = [&](std::size_t i) -> const RunMetrics& {
      return rule_of[ci] < 0 ? metrics[i] : design.along_rules[i][static_cast<std::size_t>(rule_of[ci])];
    };
    const bool share = !cell.paper.status.empty();
    CellResult res;
    res.cell = cell;
    if (cell.per_channel) res.channel = channel;
    const std::size_t first = c * per_column;
    std::vector<std::optional<double>> v, other;
    for (std::size_t i = 0; i < n; ++i) {
      v.push_back(value(run_metrics(first + i), channel));
      out.sample_cells[i][ci] = v.back();
      if (cell.per_channel) other.push_back(value(run_metrics(first + i), other_channel_of(channel)));
    }
    res.band = band_of(v, share);
    res.verdict = verdict_of(cell, res.band);
    if (cell.per_channel) {
      res.other_channel = other_channel_of(channel);
      const CellBand b = band_of(other, share);
      if (b.runs > 0) res.other = b;
    }
    // The nominal band along the cell's own windows (the declared, or its own), then under
    // each alternative rule.
    const std::size_t own = rule_of[ci] < 0 ? 0 : 1 + spec.windows.size() + static_cast<std::size_t>(rule_of[ci]);
    for (std::size_t w = 0; w < 1 + spec.windows.size(); ++w) {
      std::vector<std::optional<double>> a;
      for (std::size_t s = 0; s < s_alt; ++s)
        a.push_back(value(alt[(c * s_alt + s) * rules + (w == 0 ? own : w)], channel));
      if (w == 0) {
        res.nominal = band_of(a, share);
      } else {
        res.windows.push_back(band_of(a, share));
      }
    }
    // Morris: trajectory t's points, then its seed-only step.
    std::vector<std::vector<std::optional<double>>> y(r);
    std::vector<double> noise;
    for (std::size_t t = 0; t < r; ++t) {
      const std::size_t at = first + n + t * (k + 2);
      for (std::size_t q = 0; q <= k; ++q) y[t].push_back(value(run_metrics(at + q), channel));
      const auto a = y[t].front(), b = value(run_metrics(at + k + 1), channel);
      if (a && b) noise.push_back(*b - *a);
    }
    if (r > 0) res.sensitivity = morris_indices(d.morris, y, k);
    res.seed_noise.effects = noise.size();
    for (double e : noise) res.seed_noise.mu_star += std::fabs(e) / static_cast<double>(noise.size());
    explain_if_wide(res, v, share, as_paper[c], spec, out.sample_values);
    out.cells.push_back(std::move(res));
  }
  return out;
}

}  // namespace magnav::experiments
