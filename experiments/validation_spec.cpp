#include "experiments/validation_spec.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "core/track.hpp"
#include "sim/scenario.hpp"

namespace magnav::experiments {

namespace {

constexpr std::size_t kMaxCalibratedCells = 3;  // the budget: every other cell is a prediction

CellRole parse_role(JsonObject& o) {
  const std::string r = o.choice("role", {"calibrated", "predicted", "input"});
  return r == "calibrated" ? CellRole::calibrated : r == "input" ? CellRole::input : CellRole::predicted;
}

ValidationParameter read_parameter(JsonObject o, const std::vector<sim::Scenario>& scenarios) {
  ValidationParameter p;
  p.path = o.string("path");
  JsonArray range = o.array("uniform");
  if (range.size() != 2) range.fail_here("expected [lo, hi]");
  p.lo = range.number(0);
  p.hi = range.number(1);
  if (!(p.lo < p.hi)) range.fail_here("lo must be below hi");
  p.source = o.string("source");
  o.finish();
  // Both ends must be values the scenario accepts, in every column's scenario.
  for (const sim::Scenario& base : scenarios) {
    if (!sim::scenario_value(base, p.path)) o.fail("path", "no scenario field \"" + p.path + "\"");
    for (double v : {p.lo, p.hi}) {
      sim::Scenario sc = base;
      sim::set_scenario_value(sc, p.path, v, {o.source(), o.path() + "/uniform"});
      try {
        sim::finalize_scenario(sc);
      } catch (const InputError& e) {
        throw InputError(o.source() + ": " + o.path() + "/uniform: " + e.what());
      }
    }
  }
  return p;
}

ValidationCell read_cell(JsonObject o, const std::vector<ValidationColumn>& columns) {
  ValidationCell c;
  c.name = o.string("name");
  c.column = o.string("column");
  bool known = false;
  for (const ValidationColumn& col : columns) known = known || col.key == c.column;
  if (!known) o.fail("column", "no column \"" + c.column + "\"");
  c.table_row = o.string("table_row");
  if (auto m = o.optional_string("error_metric")) {
    c.metric = *m;
    c.per_channel = true;
  } else if (auto r = o.optional_string("run_metric")) {
    c.metric = *r;
    c.per_channel = false;
  } else {
    o.fail_here("a cell needs error_metric (per channel) or run_metric");
  }
  c.paper.value = o.optional_number("paper");
  c.paper.upper_bound = o.optional_number("paper_below");
  c.paper.status = o.optional_string("paper_status").value_or("");
  c.paper.none = o.boolean_or("paper_none", false);
  const int given = (c.paper.value ? 1 : 0) + (c.paper.upper_bound ? 1 : 0) + (c.paper.status.empty() ? 0 : 1) + (c.paper.none ? 1 : 0);
  if (given != 1) o.fail_here("a cell needs exactly one of paper, paper_below, paper_status, paper_none");
  if (auto kind = o.optional_string("status_in")) {
    if (c.paper.status.empty()) o.fail("status_in", "only for a cell with paper_status");
    if (!region_kind_from_name(*kind)) o.fail("status_in", "no region kind \"" + *kind + "\"");
    c.status_in_kind = *kind;
  }
  c.completed_runs_only = o.boolean_or("completed_runs_only", false);
  c.unit = o.optional_string("unit").value_or("");
  c.role = parse_role(o);
  c.why = o.optional_string("why").value_or("");
  if (c.role != CellRole::predicted && c.why.empty()) o.fail("why", "a calibrated or input cell says why");
  o.finish();
  return c;
}

}  // namespace

const char* cell_role_name(CellRole r) {
  switch (r) {
    case CellRole::calibrated: return "calibrated";
    case CellRole::predicted: return "predicted";
    case CellRole::input: return "input";
  }
  return "";
}

ValidationSpec load_validation_spec(const std::string& path, const std::vector<ValidationColumn>& columns) {
  const nlohmann::json doc = parse_json_file(path);
  JsonObject o(doc, path, "");
  ValidationSpec s;
  s.source = path;
  s.name = o.optional_string("name").value_or(std::filesystem::path(path).stem().string());
  o.optional_string("description");
  s.samples = static_cast<std::size_t>(o.integer("samples", 2, 1000000));
  JsonObject morris = o.object("morris");
  s.morris_trajectories = static_cast<std::size_t>(morris.integer("trajectories", 2, 10000));
  s.morris_levels = static_cast<int>(morris.integer("levels", 2, 64));
  morris.finish();
  s.seed = static_cast<uint64_t>(o.integer("seed", 0, 1LL << 50));

  std::vector<sim::Scenario> scenarios;
  for (const ValidationColumn& c : columns) scenarios.push_back(sim::load_scenario_file(c.scenario));
  JsonArray params = o.array("parameters");
  if (params.size() == 0) params.fail_here("at least one parameter");
  for (std::size_t i = 0; i < params.size(); ++i) {
    s.parameters.push_back(read_parameter(params.object(i), scenarios));
    for (std::size_t j = 0; j + 1 < s.parameters.size(); ++j) {
      if (s.parameters[j].path == s.parameters.back().path) params.object(i).fail("path", "listed twice");
    }
  }
  JsonArray cells = o.array("cells");
  for (std::size_t i = 0; i < cells.size(); ++i) s.cells.push_back(read_cell(cells.object(i), columns));
  std::size_t calibrated = 0;
  for (const ValidationCell& c : s.cells) calibrated += c.role == CellRole::calibrated ? 1 : 0;
  if (calibrated > kMaxCalibratedCells) {
    cells.fail_here(std::to_string(calibrated) + " cells calibrated: at most " + std::to_string(kMaxCalibratedCells));
  }
  JsonArray knobs = o.array("calibrated");
  for (std::size_t i = 0; i < knobs.size(); ++i) {
    JsonObject k = knobs.object(i);
    CalibratedKnob knob{k.string("path"), k.string("cell"), k.string("how")};
    if (!sim::scenario_value(scenarios.front(), knob.path)) k.fail("path", "no scenario field \"" + knob.path + "\"");
    bool found = false;
    for (const ValidationCell& c : s.cells) found = found || (c.name == knob.cell && c.role == CellRole::calibrated);
    if (!found) k.fail("cell", "no calibrated cell \"" + knob.cell + "\"");
    for (const ValidationParameter& p : s.parameters) {
      if (p.path == knob.path) k.fail("path", "a calibrated knob is held at its value, not sampled");
    }
    k.finish();
    s.calibrated.push_back(knob);
  }
  JsonObject alt = o.object("alternatives");
  s.alternative_seeds = static_cast<std::size_t>(alt.integer("seeds", 1, 100000));
  if (auto windows = alt.optional_array("windows")) {
    for (std::size_t i = 0; i < windows->size(); ++i) {
      JsonObject w = windows->object(i);
      WindowAlternative a;
      a.name = w.string("name");
      a.rule.turn_before_mm = w.number("turn_before_mm", Bounds::non_negative());
      a.rule.turn_after_mm = w.number("turn_after_mm", Bounds::non_negative());
      a.rule.start_transient_mm = w.number_or("start_transient_mm", a.rule.start_transient_mm, Bounds::non_negative());
      w.finish();
      s.windows.push_back(a);
    }
  }
  alt.finish();
  o.finish();
  return s;
}

}  // namespace magnav::experiments
