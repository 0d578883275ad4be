#include "experiments/provenance.hpp"

#include "core/json_reader.hpp"
#include "firmware/params.hpp"
#include "sim/scenario_fields.hpp"

namespace magnav::experiments {

const char* parameter_kind_name(ParameterKind k) {
  switch (k) {
    case ParameterKind::datasheet:
      return "datasheet";
    case ParameterKind::paper:
      return "paper";
    case ParameterKind::estimate:
      return "estimate";
    case ParameterKind::fitted:
      return "fitted";
  }
  return "";
}

const ParameterSource* Provenance::find(const std::string& path) const {
  for (const ParameterSource& p : parameters) {
    if (p.path == path) return &p;
  }
  return nullptr;
}

std::vector<std::string> Provenance::fitted_knobs() const {
  std::vector<std::string> knobs;
  for (const ParameterSource& p : parameters) {
    if (p.kind != ParameterKind::fitted) continue;
    bool seen = false;
    for (const std::string& k : knobs) seen = seen || k == p.knob;
    if (!seen) knobs.push_back(p.knob);
  }
  return knobs;
}

std::vector<std::string> model_parameter_paths() {
  std::vector<std::string> paths;
  for (const sim::ScenarioField& f : sim::scenario_fields()) {
    const std::string p = f.name;
    const bool model = p.rfind("robot.", 0) == 0 || p.rfind("environment.", 0) == 0;
    if (model && field_kind(f) != FieldKind::text) paths.push_back(p);
  }
  std::size_t n = 0;
  const fw::ParamSpec* table = fw::param_table(&n);
  for (std::size_t i = 0; i < n; ++i) paths.push_back(std::string("robot.firmware.") + table[i].path);
  return paths;
}

std::vector<std::string> unsourced_parameters(const Provenance& p) {
  std::vector<std::string> out;
  for (const std::string& path : model_parameter_paths()) {
    if (!p.find(path)) out.push_back(path);
  }
  return out;
}

Provenance load_provenance(const std::string& path) {
  const nlohmann::json doc = parse_json_file(path);
  JsonObject o(doc, path, "");
  o.optional_string("description");
  Provenance out;
  out.source = path;
  JsonArray list = o.array("parameters");
  for (std::size_t i = 0; i < list.size(); ++i) {
    JsonObject e = list.object(i);
    ParameterSource p;
    p.path = e.string("path");
    if (out.find(p.path)) e.fail("path", "listed twice");
    const std::string kind = e.choice("kind", {"datasheet", "paper", "estimate", "fitted"});
    p.kind = kind == "datasheet" ? ParameterKind::datasheet
             : kind == "paper"   ? ParameterKind::paper
             : kind == "fitted"  ? ParameterKind::fitted
                                 : ParameterKind::estimate;
    p.source = e.string("source");
    if (p.source.empty()) e.fail("source", "say where the value comes from");
    p.history = e.optional_string("history").value_or("");
    if (p.kind == ParameterKind::fitted) {
      JsonArray cells = e.array("fitted_to");
      if (cells.size() == 0) cells.fail_here("name the cells it was fitted to");
      for (std::size_t c = 0; c < cells.size(); ++c) p.fitted_to.push_back(cells.string(c));
      p.commit = e.string("commit");
      p.knob = e.optional_string("knob").value_or(p.path);
    } else {
      for (const char* key : {"fitted_to", "commit", "knob"}) {
        if (e.has(key)) e.fail(key, std::string("only for a fitted parameter (kind \"") + kind + "\")");
      }
    }
    e.finish();
    out.parameters.push_back(std::move(p));
  }
  o.finish();
  return out;
}

}  // namespace magnav::experiments
