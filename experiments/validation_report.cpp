#include "experiments/validation_report.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/format.hpp"

namespace magnav::experiments {

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json band_json(const CellBand& b) {
  nlohmann::json j = {{"median", number_or_null(b.median)},
                      {"p05", number_or_null(b.p05)},
                      {"p95", number_or_null(b.p95)},
                      {"runs", b.runs},
                      {"missing", b.missing}};
  if (b.share) j["share"] = *b.share;
  return j;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "—";
  const double a = std::fabs(v);
  return format(a >= 100 ? "%.0f" : a >= 10 ? "%.1f" : "%.2f", v);
}

// Parameters by mu*, largest first.
std::vector<std::size_t> by_influence(const std::vector<MorrisIndex>& s) {
  std::vector<std::size_t> order(s.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return s[a].mu_star > s[b].mu_star; });
  return order;
}

// The cells whose band is wider than ±30 % of its median, and what makes them so.
std::string wide_bands_markdown(const ValidationSpec& spec, const ValidationResult& r) {
  std::string md =
      "\n## Wide bands, and what makes them wide\n\nA band wider than ±30 % of its median says little. "
      "For each, the same cell over the sets whose run ended as the paper's did (a lost run mixed with "
      "completed ones widens a band), and over the sets with the parameter that moves the cell most (Morris "
      "mu*) in the middle third of its prior (one prior widens it); and the parameter the sets above the "
      "90th percentile have farthest from the middle of its prior, with their mean place in it (0: its low "
      "end, 1: its high end): what the upper tail is made of.\n\n";
  md +=
      "| cell | band | ended as the paper's | parameter moving it most | its middle third | upper tail: parameter "
      "(place) |\n"
      "|---|---|---|---|---|---|\n";
  std::size_t count = 0;
  for (const CellResult& c : r.cells) {
    if (!c.wide) continue;
    ++count;
    md += "| " + c.cell.name + " | " + band_text(c.band) + " | " +
          (c.ended_as_paper ? band_text(*c.ended_as_paper) : "—") + " | " +
          (c.dominant ? "`" + spec.parameters[*c.dominant].path + "`" : std::string("—")) + " | " +
          (c.dominant_middle ? band_text(*c.dominant_middle) : "—") + " | " +
          (c.tail_parameter ? "`" + spec.parameters[*c.tail_parameter].path + "` (" + format("%.2f", c.tail_place) + ")"
                            : std::string("—")) +
          " |\n";
  }
  if (count == 0) md += "| (none) | | | | | |\n";
  return md;
}

// Every parameter's kind and source, and the knobs fitted to Table I against the budget.
std::string provenance_markdown(const ValidationSpec& spec, const ValidationResult& r) {
  const std::vector<std::string> knobs = spec.provenance.fitted_knobs();
  std::string md = "\n## Where each parameter comes from\n\nFrom `" + spec.provenance.source +
                   "`: a datasheet, a quoted sentence of the paper, a stated estimate, or fitted to a Table I cell. ";
  md += format("Knobs fitted to Table I, earlier fits included: %zu (", knobs.size());
  for (std::size_t i = 0; i < knobs.size(); ++i) md += (i ? ", " : "") + std::string("`") + knobs[i] + "`";
  md += format("); the budget is %zu: ", kMaxCalibratedKnobs);
  md += knobs.size() > kMaxCalibratedKnobs ? "**over-calibrated**.\n\n" : "within it.\n\n";
  const std::vector<std::string> unsourced = unsourced_parameters(spec.provenance);
  if (unsourced.empty()) {
    md += "Every parameter of the model a scenario can set is listed.\n\n";
  } else {
    md += format("**%zu parameters of the model have no entry:**", unsourced.size());
    for (const std::string& u : unsourced) md += " `" + u + "`";
    md += "\n\n";
  }
  md += "| parameter | value | kind | source | fitted to |\n|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < spec.provenance.parameters.size(); ++k) {
    const ParameterSource& p = spec.provenance.parameters[k];
    std::string fitted;
    for (std::size_t i = 0; i < p.fitted_to.size(); ++i) fitted += (i ? "; " : "") + p.fitted_to[i];
    if (!p.commit.empty()) fitted += " (" + p.commit + ")";
    md += "| `" + p.path + "` | " + r.provenance_values[k] + " | " + parameter_kind_name(p.kind) + " | " + p.source +
          (p.history.empty() ? "" : " *History:* " + p.history) + " | " + (fitted.empty() ? "—" : fitted) + " |\n";
  }
  return md;
}

}  // namespace

std::string band_text(const CellBand& b) {
  if (b.runs == 0) return "—";
  if (b.share) return format("%.0f %% of runs", 100 * *b.share);
  const std::string band = num(b.median) + " (" + num(b.p05) + "–" + num(b.p95) + ")";
  return b.measurable() ? band : band + format(", %zu of %zu sets", b.runs, b.runs + b.missing);
}

std::string paper_value_text(const ValidationCell& c) {
  const std::string unit = c.unit.empty() ? "" : " " + c.unit;
  if (c.paper.value) return num(*c.paper.value) + unit;
  if (c.paper.upper_bound) return "< " + num(*c.paper.upper_bound) + unit;
  if (c.paper.lower_bound) return "> " + num(*c.paper.lower_bound) + unit;
  if (c.paper.none) return "—";
  return c.paper.status;
}

nlohmann::json validation_to_json(const ValidationSpec& spec, const ValidationResult& r) {
  nlohmann::json j;
  j["schema"] = 1;
  j["name"] = spec.name;
  j["spec"] = spec.source;
  j["samples"] = {
      {"count", r.sample_values.size()},
      {"design", "latin_hypercube"},
      {"seeds", format("one per set: %llu to %llu", 1ULL, static_cast<unsigned long long>(r.sample_values.size()))},
      {"runs", r.runs}};
  for (const ValidationColumn& c : r.columns) {
    j["columns"].push_back(
        {{"key", c.key}, {"name", c.name}, {"scenario", c.scenario}, {"channel", channel_name(c.channel)}});
  }
  j["provenance"] = spec.provenance.source;
  j["parameters"] = nlohmann::json::array();
  for (std::size_t k = 0; k < spec.provenance.parameters.size(); ++k) {
    const ParameterSource& p = spec.provenance.parameters[k];
    nlohmann::json e = {{"path", p.path},
                        {"kind", parameter_kind_name(p.kind)},
                        {"source", p.source},
                        {"value", nlohmann::json::parse(r.provenance_values[k])}};
    if (p.kind == ParameterKind::fitted) e.update({{"fitted_to", p.fitted_to}, {"knob", p.knob}, {"commit", p.commit}});
    if (!p.history.empty()) e["history"] = p.history;
    for (const ValidationParameter& q : spec.parameters) {
      if (q.path == p.path) e["prior"] = {{"uniform", {q.lo, q.hi}}, {"why", q.source}};
    }
    j["parameters"].push_back(e);
  }
  j["unsourced"] = unsourced_parameters(spec.provenance);
  const std::vector<std::string> knobs = spec.provenance.fitted_knobs();
  j["calibrated"] = {{"knobs", knobs},
                     {"count", knobs.size()},
                     {"budget", kMaxCalibratedKnobs},
                     {"verdict", knobs.size() > kMaxCalibratedKnobs ? "over-calibrated" : "within the budget"}};
  nlohmann::json sens = {
      {"method", "morris"},
      {"trajectories", r.morris_trajectories},
      {"levels", spec.morris_levels},
      {"units", "the cell's change over each parameter's whole prior range (mean |elementary effect|)"}};
  for (const CellResult& c : r.cells) {
    nlohmann::json cell = {{"name", c.cell.name},
                           {"column", c.cell.column},
                           {"table_row", c.cell.table_row},
                           {"metric", c.cell.metric},
                           {"channel", c.channel ? nlohmann::json(channel_name(*c.channel)) : nlohmann::json(nullptr)},
                           {"unit", c.cell.unit},
                           {"role", cell_role_name(c.cell.role)},
                           {"verdict", c.verdict}};
    cell["paper"] = c.cell.paper.value ? nlohmann::json(*c.cell.paper.value) : nlohmann::json(nullptr);
    if (c.cell.paper.upper_bound) cell["paper_below"] = *c.cell.paper.upper_bound;
    if (c.cell.paper.lower_bound) cell["paper_above"] = *c.cell.paper.lower_bound;
    if (!c.cell.paper.status.empty()) cell["paper_status"] = c.cell.paper.status;
    if (c.cell.paper.none) cell["paper_none"] = true;
    if (!c.cell.why.empty()) cell["why"] = c.cell.why;
    cell.update(band_json(c.band));
    if (c.other) {
      nlohmann::json o = band_json(*c.other);
      o["channel"] = c.other_channel ? nlohmann::json(channel_name(*c.other_channel)) : nlohmann::json(nullptr);
      cell["other_channel"] = o;
    }
    cell["nominal"] = band_json(c.nominal);
    for (std::size_t w = 0; w < c.windows.size(); ++w) {
      nlohmann::json wj = band_json(c.windows[w]);
      wj["name"] = spec.windows[w].name;
      cell["windows"].push_back(wj);
    }
    if (c.wide) {
      cell["wide"] = true;
      if (c.ended_as_paper) cell["ended_as_paper"] = band_json(*c.ended_as_paper);
      if (c.dominant_middle) {
        nlohmann::json d = band_json(*c.dominant_middle);
        d["parameter"] = spec.parameters[*c.dominant].path;
        cell["dominant_middle_third"] = d;
      }
      if (c.tail_parameter)
        cell["upper_tail"] = {{"parameter", spec.parameters[*c.tail_parameter].path},
                              {"mean_place_in_prior", c.tail_place}};
    }
    j["cells"].push_back(cell);
    nlohmann::json s = {{"cell", c.cell.name}, {"seed_noise_mu_star", c.seed_noise.mu_star}};
    for (std::size_t k : by_influence(c.sensitivity)) {
      const MorrisIndex& m = c.sensitivity[k];
      s["parameters"].push_back({{"path", spec.parameters[k].path},
                                 {"mu_star", m.mu_star},
                                 {"mu", m.mu},
                                 {"sigma", m.sigma},
                                 {"effects", m.effects}});
    }
    sens["cells"].push_back(s);
  }
  j["sensitivity"] = sens;
  return j;
}

std::string validation_to_markdown(const ValidationSpec& spec, const ValidationResult& r) {
  std::string md = "# Validation: Table I as a prediction with uncertainty\n\n";
  md += format(
      "%zu parameter sets drawn from the priors below by Latin hypercube, one seed each (the seed draws the noise, "
      "the unit-to-unit spreads and the floor), %zu runs in all. Columns: ",
      r.sample_values.size(), r.runs);
  for (std::size_t c = 0; c < r.columns.size(); ++c) {
    md += (c ? "; " : "") + r.columns[c].name + " (" +
          r.columns[c].scenario.substr(r.columns[c].scenario.rfind('/') + 1) + ", scored on the " +
          (r.columns[c].channel == Channel::truth ? "physical error" : "robot's own estimate") + ")";
  }
  md +=
      ". A *calibrated* cell had one knob fitted to it; an *input* cell agrees by construction; every other cell is a "
      "prediction. Median and 90 % band (5th–95th percentile) over the sets.\n\n";
  md += "| cell | channel | role | paper | model: median (90 % band) | verdict |\n|---|---|---|---|---|---|\n";
  for (const CellResult& c : r.cells) {
    md += "| " + c.cell.name + " | " + (c.channel ? channel_name(*c.channel) : "run") + " | " +
          cell_role_name(c.cell.role) + " | " + paper_value_text(c.cell) + " | " + band_text(c.band) + " | " +
          c.verdict + " |\n";
  }
  md += "\nWhy the calibrated and input cells are what they are:\n\n";
  for (const CellResult& c : r.cells) {
    if (!c.cell.why.empty()) md += "- " + c.cell.name + " (" + cell_role_name(c.cell.role) + "): " + c.cell.why + "\n";
  }
  md += format(
      "\n## Under the other conventions\n\nThe other channel over the same sets; the nominal parameters over %zu seeds "
      "with the declared windows and with each other rule.\n\n",
      spec.alternative_seeds);
  md += "| cell | other channel (sets) | nominal, declared windows |";
  for (const WindowAlternative& w : spec.windows) md += " nominal, " + w.name + " |";
  md += "\n|---|---|---|";
  for (std::size_t w = 0; w < spec.windows.size(); ++w) md += "---|";
  md += "\n";
  for (const CellResult& c : r.cells) {
    md += "| " + c.cell.name + " | " +
          (c.other && c.other_channel ? channel_name(*c.other_channel) + (": " + band_text(*c.other))
                                      : std::string("—")) +
          " | " + band_text(c.nominal) + " |";
    for (const CellBand& b : c.windows) md += " " + band_text(b) + " |";
    md += "\n";
  }
  md += format(
      "\n## What moves each cell\n\nMorris screening, %zu trajectories of %d levels: mu* is the mean |change| of "
      "the cell when one parameter moves, scaled to its whole prior range; the seed alone moves it by the noise "
      "figure. The three largest:\n\n",
      r.morris_trajectories, spec.morris_levels);
  md += "| cell | seed noise | 1st | 2nd | 3rd |\n|---|---|---|---|---|\n";
  for (const CellResult& c : r.cells) {
    md += "| " + c.cell.name + " | " + num(c.seed_noise.mu_star) + " |";
    const auto order = by_influence(c.sensitivity);
    for (std::size_t i = 0; i < 3 && i < order.size(); ++i) {
      md += " `" + spec.parameters[order[i]].path + "` " + num(c.sensitivity[order[i]].mu_star) + " |";
    }
    md += "\n";
  }
  md += wide_bands_markdown(spec, r);
  md += "\n## Parameters sampled\n\n| parameter | prior (uniform) | nominal | why this prior |\n|---|---|---|---|\n";
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const ValidationParameter& p = spec.parameters[k];
    md += "| `" + p.path + "` | " + format("%g – %g", p.lo, p.hi) + " | " + format("%g", r.nominal[k]) + " | " +
          p.source + " |\n";
  }
  md += provenance_markdown(spec, r);
  return md;
}

std::string validation_samples_csv(const ValidationSpec& spec, const ValidationResult& r) {
  std::string s = "sample,seed";
  for (const ValidationParameter& p : spec.parameters) s += "," + p.path;
  for (const CellResult& c : r.cells) s += ",\"" + c.cell.name + "\"";
  s += "\n";
  for (std::size_t i = 0; i < r.sample_values.size(); ++i) {
    s += format("%zu,%zu", i, i + 1);
    for (double v : r.sample_values[i]) s += format(",%.9g", v);
    for (const auto& v : r.sample_cells[i]) s += v ? format(",%.9g", *v) : std::string(",");
    s += "\n";
  }
  return s;
}

}  // namespace magnav::experiments
