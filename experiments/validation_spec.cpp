#include "experiments/validation_spec.hpp"

#include <algorithm>
#include <filesystem>

#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "core/track.hpp"
#include "sim/scenario.hpp"

namespace magnav::experiments {

namespace {

// A cell's declared role: "input" (it agrees by how the scene was built), or none; whether
// it is calibrated or predicted follows from the provenance (derive_roles).
CellRole parse_role(JsonObject& o) {
  if (!o.has("role")) return CellRole::predicted;
  const std::string r = o.string("role");
  if (r != "input") {
    o.fail("role",
           "only \"input\" is declared: whether a cell is calibrated or predicted follows from provenance.json "
           "(a fitted parameter's fitted_to), got \"" +
               r + "\"");
  }
  return CellRole::input;
}

// A scenario with one value set, compiled: the value must be one the scenario accepts.
void check_settable(const sim::ScenarioSpec& base, const std::string& path, const nlohmann::json& v,
                    const JsonObject& o, const std::string& at) {
  if (!sim::scenario_value(base, path)) o.fail(at, "no scenario field \"" + path + "\"");
  sim::ScenarioSpec sc = base;
  sim::set_scenario_value(sc, path, v, {o.source(), o.path() + "/" + at});
  try {
    sim::compile_scenario(sc);
  } catch (const InputError& e) {
    throw InputError(o.source() + ": " + o.path() + "/" + at + ": " + e.what());
  }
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
    if (!sim::scenario_value(base.spec, p.path)) o.fail("path", "no scenario field \"" + p.path + "\"");
    for (double v : {p.lo, p.hi}) check_settable(base.spec, p.path, v, o, "uniform");
  }
  return p;
}

ValidationCell read_cell(JsonObject o, const std::vector<ValidationColumn>& columns, bool landmark) {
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
  c.divide_by = o.optional_string("divide_by").value_or("");
  c.absolute = o.boolean_or("absolute", false);
  c.paper.status = o.optional_string("paper_status").value_or("");
  if (!c.paper.status.empty()) {
    if (c.per_channel || c.metric != "status")
      o.fail(c.per_channel ? "error_metric" : "run_metric",
             "a paper_status cell reads the run's status: run_metric \"status\"");
  } else {
    // Each path resolved now, so that a path metrics.json has no figure at is refused here.
    for (const Channel ch : {Channel::truth, Channel::estimated}) {
      const std::string prefix = c.per_channel ? std::string("by_channel.") + channel_name(ch) + "." : "";
      const std::size_t at = ch == Channel::truth ? 0 : 1;
      c.figure[at] = run_figure_at(prefix + c.metric);
      if (!c.figure[at])
        o.fail(c.per_channel ? "error_metric" : "run_metric", "metrics.json has no figure at \"" + c.metric + "\"");
      if (!c.divide_by.empty()) {
        c.divisor[at] = run_figure_at(prefix + c.divide_by);
        if (!c.divisor[at]) o.fail("divide_by", "metrics.json has no figure at \"" + c.divide_by + "\"");
      }
    }
  }
  c.paper.value = o.optional_number("paper");
  c.paper.upper_bound = o.optional_number("paper_below");
  c.paper.lower_bound = o.optional_number("paper_above");
  c.paper.none = o.boolean_or("paper_none", false);
  const int given = (c.paper.value ? 1 : 0) + (c.paper.upper_bound ? 1 : 0) + (c.paper.lower_bound ? 1 : 0) +
                    (c.paper.status.empty() ? 0 : 1) + (c.paper.none ? 1 : 0);
  if (given != 1) o.fail_here("a cell needs exactly one of paper, paper_below, paper_above, paper_status, paper_none");
  if (auto kind = o.optional_string("status_in")) {
    if (c.paper.status.empty()) o.fail("status_in", "only for a cell with paper_status");
    if (!region_kind_from_name(*kind)) o.fail("status_in", "no region kind \"" + *kind + "\"");
    c.status_in_kind = *kind;
  }
  c.completed_runs_only = o.boolean_or("completed_runs_only", false);
  c.unit = o.optional_string("unit").value_or("");
  c.role = landmark ? CellRole::landmark : parse_role(o);
  if (auto w = o.optional_object("window")) {
    if (!landmark)
      o.fail("window", "only a landmark is read along windows of its own: Table I's cells keep the declared ones");
    RegionRule rule;
    rule.turn_before_mm = w->number("turn_before_mm", Bounds::non_negative());
    rule.turn_after_mm = w->number("turn_after_mm", Bounds::non_negative());
    rule.start_transient_mm = w->number_or("start_transient_mm", rule.start_transient_mm, Bounds::non_negative());
    if (w->string("why").empty()) w->fail("why", "say how the window follows from the track's geometry");
    w->finish();
    c.window = rule;
  }
  c.why = o.optional_string("why").value_or("");
  if (c.role != CellRole::predicted && c.why.empty())
    o.fail("why", landmark ? "a landmark says what the paper shows" : "an input cell says why");
  if (c.role == CellRole::predicted && !c.why.empty())
    o.fail("why", "only for an input cell or a landmark (a calibrated cell's why is its fits)");
  o.finish();
  return c;
}

// The provenance file the spec names (relative to the spec), checked against the spec: every
// path a scenario field, every sampled parameter listed, every fitted one fitted to cells
// of the spec, every calibrated cell named by a fitted one.
void read_provenance(ValidationSpec& s, JsonObject& o, const std::string& path,
                     const std::vector<sim::Scenario>& scenarios) {
  const std::string file = o.string("provenance");
  const std::filesystem::path at = std::filesystem::path(path).parent_path() / file;
  s.provenance = load_provenance(at.string());
  for (const ParameterSource& p : s.provenance.parameters) {
    if (!sim::scenario_value(scenarios.front().spec, p.path)) {
      throw InputError(s.provenance.source + ": " + p.path + ": no scenario field");
    }
    for (const std::string& cell : p.fitted_to) {
      bool known = cell == "Table I";
      for (const ValidationCell& c : s.cells) known = known || (c.name == cell && c.role != CellRole::landmark);
      if (!known)
        throw InputError(s.provenance.source + ": " + p.path + ": fitted_to: no Table I cell \"" + cell + "\"");
    }
  }
  for (const ValidationParameter& q : s.parameters) {
    if (!s.provenance.find(q.path))
      throw InputError(path + ": parameter " + q.path + " has no entry in " + s.provenance.source);
  }
}

// Each Table I cell's role from the record: calibrated where a fitted parameter was fitted
// to it, by name or to "Table I" as a whole (a grid scored on every cell has used every
// cell), its why the fits; an input cell stays one (it agrees by how the scene was built,
// whatever was fitted); every other cell is predicted. Landmarks are no Table I cell.
void derive_roles(ValidationSpec& s) {
  for (ValidationCell& c : s.cells) {
    if (c.role == CellRole::landmark || c.role == CellRole::input) continue;
    std::vector<std::string> named, whole;
    for (const ParameterSource& p : s.provenance.parameters) {
      if (p.kind != ParameterKind::fitted) continue;
      for (const std::string& f : p.fitted_to) {
        std::vector<std::string>& into = f == "Table I" ? whole : named;
        if ((f == "Table I" || f == c.name) && std::find(into.begin(), into.end(), p.knob) == into.end())
          into.push_back(p.knob);
      }
    }
    if (named.empty() && whole.empty()) continue;
    c.role = CellRole::calibrated;
    const auto list = [](const std::vector<std::string>& knobs) {
      std::string t;
      for (const std::string& k : knobs) t += (t.empty() ? "" : ", ") + k;
      return t;
    };
    c.why = "fitted: " + (named.empty() ? "" : list(named) + " to this cell") +
            (named.empty() || whole.empty() ? "" : "; ") +
            (whole.empty() ? "" : list(whole) + " to Table I as a whole") + " (" + s.provenance.source + ")";
  }
}

Hypothesis read_hypothesis(JsonObject h, const ValidationSpec& s, const std::vector<ValidationColumn>& columns,
                           const std::vector<sim::Scenario>& scenarios) {
  Hypothesis out;
  out.name = h.string("name");
  for (const Hypothesis& other : s.hypotheses) {
    if (other.name == out.name) h.fail("name", "listed twice");
  }
  out.rationale = h.string("rationale");
  if (out.rationale.empty()) h.fail("rationale", "say why, physically, before it is run");
  if (auto cols = h.optional_array("columns")) {
    for (std::size_t i = 0; i < cols->size(); ++i) {
      out.columns.push_back(cols->string(i));
      bool known = false;
      for (const ValidationColumn& c : columns) known = known || c.key == out.columns.back();
      if (!known) cols->fail_here("no column \"" + out.columns.back() + "\"");
    }
  }
  if (auto list = h.optional_array("rederived")) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      out.rederived.push_back(list->string(i));
      const ParameterSource* src = s.provenance.find(out.rederived.back());
      if (!src || src->kind != ParameterKind::fitted)
        list->fail_here("\"" + out.rederived.back() + "\" is no fitted parameter");
    }
  }
  if (auto priors = h.optional_object("priors")) {
    for (const auto& [key, value] : priors->entries()) {
      ValidationParameter q;
      for (const ValidationParameter& p : s.parameters) {
        if (p.path == key) q = p;
      }
      if (q.path.empty()) priors->fail(key, "not a sampled parameter");
      if (!value->is_array() || value->size() != 2 || !(*value)[0].is_number() || !(*value)[1].is_number())
        priors->fail(key, "expected [lo, hi]");
      q.lo = (*value)[0].get<double>();
      q.hi = (*value)[1].get<double>();
      if (!(q.lo < q.hi)) priors->fail(key, "lo must be below hi");
      for (std::size_t c = 0; c < columns.size(); ++c) {
        for (double v : {q.lo, q.hi}) check_settable(scenarios[c].spec, key, v, *priors, key);
      }
      q.source = "the variant's rule";
      out.priors.push_back(q);
    }
    priors->finish();
  }
  JsonObject patch = h.object("patch");
  for (const auto& [key, value] : patch.entries()) {
    const ParameterSource* src = s.provenance.find(key);
    bool rederived = false;
    for (const std::string& r : out.rederived) rederived = rederived || r == key;
    if (src && src->kind == ParameterKind::fitted && !rederived) {
      patch.fail(key,
                 "a fitted parameter: a variant may not re-fit it (list it under rederived when a blind rule sets it)");
    }
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (out.applies_to(columns[c].key)) check_settable(scenarios[c].spec, key, *value, patch, key);
    }
    out.patch.emplace_back(key, *value);
  }
  patch.finish();
  for (const std::string& r : out.rederived) {
    bool set = false;
    for (const auto& [key, value] : out.patch) set = set || key == r;
    if (!set) h.fail("rederived", "\"" + r + "\" is re-derived but the patch does not set it");
  }
  h.finish();
  return out;
}

}  // namespace

bool Hypothesis::applies_to(const std::string& column) const {
  if (columns.empty()) return true;
  for (const std::string& c : columns) {
    if (c == column) return true;
  }
  return false;
}

const char* cell_role_name(CellRole r) {
  switch (r) {
    case CellRole::calibrated:
      return "calibrated";
    case CellRole::predicted:
      return "predicted";
    case CellRole::input:
      return "input";
    case CellRole::landmark:
      return "landmark";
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
  for (std::size_t i = 0; i < cells.size(); ++i) s.cells.push_back(read_cell(cells.object(i), columns, false));
  JsonArray landmarks = o.array("landmarks");
  for (std::size_t i = 0; i < landmarks.size(); ++i) s.cells.push_back(read_cell(landmarks.object(i), columns, true));
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (s.cells[i].name == s.cells[j].name)
        throw InputError(path + ": cell \"" + s.cells[i].name + "\" listed twice");
    }
  }
  read_provenance(s, o, path, scenarios);
  derive_roles(s);
  if (auto hyps = o.optional_array("hypotheses")) {
    for (std::size_t i = 0; i < hyps->size(); ++i)
      s.hypotheses.push_back(read_hypothesis(hyps->object(i), s, columns, scenarios));
  }
  s.default_rule = o.string("default_rule");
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
