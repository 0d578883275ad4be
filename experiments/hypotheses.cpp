#include "experiments/hypotheses.hpp"

#include <cmath>

#include "core/format.hpp"
#include "experiments/validation_report.hpp"

namespace magnav::experiments {

namespace {

VariantResult scored_variant(std::string name, std::string rationale, const Hypothesis* h,
                             std::vector<CellResult> cells) {
  VariantResult v;
  v.name = std::move(name);
  v.rationale = std::move(rationale);
  v.hypothesis = h;
  v.cells = std::move(cells);
  for (const CellResult& c : v.cells) {
    const bool inside = paper_inside(c.cell, c.band);
    if (c.cell.role == CellRole::predicted && !c.cell.paper.none) {
      ++v.predicted;
      v.predicted_inside += inside ? 1 : 0;
    } else if (c.cell.role == CellRole::landmark && !c.cell.paper.none) {
      ++v.landmarks;
      v.landmarks_inside += inside ? 1 : 0;
      v.landmarks_unmeasurable += c.band.measurable() ? 0 : 1;
    }
  }
  return v;
}

// Whether the columns' scenarios already hold every value the patch sets.
bool patch_applied(const Hypothesis& h, const std::vector<ValidationColumn>& columns) {
  for (const ValidationColumn& c : columns) {
    if (!h.applies_to(c.key)) continue;
    const sim::Scenario sc = sim::load_scenario_file(c.scenario);
    for (const auto& [path, value] : h.patch) {
      const auto now = sim::scenario_value(sc.spec, path);
      if (!now || *now != value) return false;
    }
  }
  return true;
}

// The spec as the variant runs it: its priors in place of the spec's.
ValidationSpec spec_for(const ValidationSpec& spec, const Hypothesis& h) {
  ValidationSpec s = spec;
  for (const ValidationParameter& q : h.priors) {
    for (ValidationParameter& p : s.parameters) {
      if (p.path == q.path) p = q;
    }
  }
  return s;
}

}  // namespace

std::size_t knobs_kept(const Provenance& p, const Hypothesis* h) {
  std::size_t kept = 0;
  for (const std::string& knob : p.fitted_knobs()) {
    bool all = h != nullptr;
    for (const ParameterSource& s : p.parameters) {
      if (s.kind != ParameterKind::fitted || s.knob != knob || !h) continue;
      bool listed = false;
      for (const std::string& r : h->rederived) listed = listed || r == s.path;
      all = all && listed;
    }
    kept += all ? 0 : 1;
  }
  return kept;
}

std::size_t pick_default_variant(const std::vector<VariantResult>& variants) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < variants.size(); ++i) {
    const VariantResult &a = variants[i], &b = variants[best];
    if (a.predicted_inside > b.predicted_inside ||
        (a.predicted_inside == b.predicted_inside && a.landmarks_inside > b.landmarks_inside)) {
      best = i;
    }
  }
  return best;
}

HypothesesResult run_hypotheses(const ValidationSpec& spec, const std::vector<ValidationColumn>& columns,
                                const ValidationResult& baseline, std::size_t samples, int jobs,
                                const ValidationProgress& progress) {
  HypothesesResult out;
  out.variants.push_back(scored_variant("baseline", "the scenarios as they are", nullptr, baseline.cells));
  out.variants.back().applied = true;
  out.variants.back().knobs = knobs_kept(spec.provenance, nullptr);
  for (const Hypothesis& h : spec.hypotheses) {
    const ValidationResult r = run_validation(
        spec_for(spec, h), columns, samples, 0, jobs,
        [&](const std::string&, std::size_t d, std::size_t total) {
          if (progress) progress("variant " + h.name, d, total);
        },
        &h, true);
    out.variants.push_back(scored_variant(h.name, h.rationale, &h, r.cells));
    out.variants.back().applied = patch_applied(h, columns);
    out.variants.back().knobs = knobs_kept(spec.provenance, &h);
  }
  out.chosen = pick_default_variant(out.variants);
  return out;
}

nlohmann::json hypotheses_to_json(const ValidationSpec& spec, const HypothesesResult& r) {
  nlohmann::json j = {{"default_rule", spec.default_rule},
                      {"default", r.variants[r.chosen].name},
                      {"default_applied", r.variants[r.chosen].applied}};
  j["hypotheses"] = nlohmann::json::array();
  for (const VariantResult& v : r.variants) {
    nlohmann::json h = {{"name", v.name},
                        {"rationale", v.rationale},
                        {"predicted_inside", v.predicted_inside},
                        {"predicted", v.predicted},
                        {"landmarks_inside", v.landmarks_inside},
                        {"landmarks_count", v.landmarks},
                        {"landmarks_not_measurable", v.landmarks_unmeasurable},
                        {"applied", v.applied},
                        {"calibrated_knobs", v.knobs},
                        {"calibration", v.knobs > kMaxCalibratedKnobs ? "over-calibrated" : "within the budget"}};
    h["patch"] = nlohmann::json::object();
    if (v.hypothesis) {
      for (const auto& [path, value] : v.hypothesis->patch) h["patch"][path] = value;
      h["columns"] = v.hypothesis->columns.empty() ? nlohmann::json("all") : nlohmann::json(v.hypothesis->columns);
      h["rederived"] = v.hypothesis->rederived;
      for (const ValidationParameter& q : v.hypothesis->priors) h["priors"][q.path] = {q.lo, q.hi};
    }
    h["cells"] = nlohmann::json::array();
    h["landmarks"] = nlohmann::json::array();
    for (const CellResult& c : v.cells) {
      const auto value = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
      nlohmann::json cj = {{"name", c.cell.name},
                           {"column", c.cell.column},
                           {"role", cell_role_name(c.cell.role)},
                           {"paper", paper_value_text(c.cell)},
                           {"median", value(c.band.median)},
                           {"p05", value(c.band.p05)},
                           {"p95", value(c.band.p95)},
                           {"runs", c.band.runs},
                           {"inside", paper_inside(c.cell, c.band)}};
      if (c.band.share) cj["share"] = *c.band.share;
      h[c.cell.role == CellRole::landmark ? "landmarks" : "cells"].push_back(cj);
    }
    j["hypotheses"].push_back(h);
  }
  return j;
}

namespace {

// "baseline (the scenarios hold strip-bent)": the variants already applied to the scenarios.
std::string variant_title(const HypothesesResult& r, const VariantResult& v) {
  if (v.hypothesis) return v.name;
  std::string held;
  for (const VariantResult& w : r.variants) {
    if (w.hypothesis && w.applied) held += (held.empty() ? "" : ", ") + w.name;
  }
  return held.empty() ? v.name : v.name + " (the scenarios hold " + held + ")";
}

// "2 of 3 landmarks (1 not measurable)"
std::string landmarks_text(const VariantResult& v) {
  std::string t = format("%zu of %zu landmarks", v.landmarks_inside, v.landmarks);
  if (v.landmarks_unmeasurable > 0) t += format(" (%zu not measurable)", v.landmarks_unmeasurable);
  return t;
}

}  // namespace

std::string hypotheses_summary_markdown(const HypothesesResult& r) {
  std::string md = "## The model variants (hypotheses.md)\n\n";
  for (const VariantResult& v : r.variants) {
    md += format("- %s%s: %zu of %zu predicted cells inside their bands, %s, %zu knobs fitted to Table I%s\n",
                 variant_title(r, v).c_str(), &v == &r.variants[r.chosen] ? " (**default**)" : "", v.predicted_inside,
                 v.predicted, landmarks_text(v).c_str(), v.knobs,
                 v.knobs > kMaxCalibratedKnobs ? " (over-calibrated)" : "");
  }
  return md;
}

std::string hypotheses_to_markdown(const ValidationSpec& spec, const HypothesesResult& r) {
  std::string md = "# Why the model misses: the explanations as model variants\n\n";
  md +=
      "Each variant is the model with the values of its patch set, each written with its physical rationale before it "
      "was run. Every variant goes through the same validation as the model: the same priors, parameter sets and "
      "seeds, "
      "the same windows and channels, nothing re-fitted (a patch may not touch a fitted parameter). Each cell: median "
      "and 90 % band over the parameter sets; ✓ where the paper's value agrees with the band.\n\n";
  md += "Rule for the default model, declared before the runs: " + spec.default_rule + "\n\n";
  const VariantResult& chosen = r.variants[r.chosen];
  md += "**Default: " + variant_title(r, chosen) + "** (" +
        format("%zu of %zu predicted cells, %s", chosen.predicted_inside, chosen.predicted,
               landmarks_text(chosen).c_str()) +
        ")";
  md += chosen.applied ? ": the scenarios hold it.\n\n"
                       : ". **The scenarios do not hold it yet: apply its patch to the scenario files.**\n\n";
  md += "## Variants\n\n";
  for (const VariantResult& v : r.variants) {
    md += "- **" + v.name + "**: " + v.rationale;
    if (v.hypothesis) {
      md += " Patch:";
      for (const auto& [path, value] : v.hypothesis->patch) md += " `" + path + " = " + value.dump() + "`";
      if (!v.hypothesis->columns.empty()) {
        md += " (columns:";
        for (const std::string& c : v.hypothesis->columns) md += " " + c;
        md += ")";
      }
      md += ".";
    }
    if (v.hypothesis) {
      for (const ValidationParameter& q : v.hypothesis->priors)
        md += format(" Prior of `%s`: %g – %g.", q.path.c_str(), q.lo, q.hi);
    }
    md += format(" Predicted cells inside: %zu of %zu; landmarks: %s; knobs fitted to Table I: %zu%s.\n",
                 v.predicted_inside, v.predicted, landmarks_text(v).c_str(), v.knobs,
                 v.knobs > kMaxCalibratedKnobs ? " (over-calibrated)" : "");
  }
  for (const bool landmarks : {false, true}) {
    md += landmarks ? "\n## Landmarks of the figures (held out from every calibration)\n\n" : "\n## Table I cells\n\n";
    md += "| cell | role | paper |";
    for (const VariantResult& v : r.variants) md += " " + v.name + " |";
    md += "\n|---|---|---|";
    for (std::size_t i = 0; i < r.variants.size(); ++i) md += "---|";
    md += "\n";
    for (std::size_t c = 0; c < r.variants.front().cells.size(); ++c) {
      const ValidationCell& cell = r.variants.front().cells[c].cell;
      if ((cell.role == CellRole::landmark) != landmarks) continue;
      md += "| " + cell.name + " | " + cell_role_name(cell.role) + " | " + paper_value_text(cell) + " |";
      for (const VariantResult& v : r.variants) {
        md += " " + band_text(v.cells[c].band) + (paper_inside(cell, v.cells[c].band) ? " ✓" : "") + " |";
      }
      md += "\n";
    }
  }
  md += "\nLandmarks: what each measures and why its bound is what it is:\n\n";
  for (const CellResult& c : r.variants.front().cells) {
    if (c.cell.role == CellRole::landmark) md += "- " + c.cell.name + ": " + c.cell.why + "\n";
  }
  return md;
}

}  // namespace magnav::experiments
