// The explanations of a miss, each a model variant (ValidationSpec::hypotheses), run through
// the same validation as the model itself: the same priors, parameter sets and seeds, the
// same windows and channels, nothing re-fitted. Each variant's cells and landmarks are
// scored against the paper, and a rule declared in the spec before the runs picks the
// default model among them.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/validation.hpp"

namespace magnav::experiments {

struct VariantResult {
  std::string name, rationale;                      // "baseline": the scenarios as they are
  const Hypothesis* hypothesis = nullptr;           // null for the baseline
  std::vector<CellResult> cells;                    // as ValidationResult::cells (bands only)
  std::size_t predicted = 0, predicted_inside = 0;  // Table I cells with role predicted
  // Landmarks with a paper value to hold the band to, those it agrees with, and those whose
  // event most sets cannot measure (CellBand::measurable).
  std::size_t landmarks = 0, landmarks_inside = 0, landmarks_unmeasurable = 0;
  bool applied = false;   // the scenarios already hold every value of its patch
  std::size_t knobs = 0;  // the knobs fitted to Table I the variant still has
};

struct HypothesesResult {
  std::vector<VariantResult> variants;  // the baseline first, then the spec's order
  std::size_t chosen = 0;               // the default the rule picks
};

// The knobs fitted to Table I a variant keeps: all of the provenance's, less those whose
// every parameter it re-derives.
std::size_t knobs_kept(const Provenance& p, const Hypothesis* h);

// The rule, as the spec records it: the variant with the most predicted cells inside their
// bands; ties broken by the most landmarks inside; then the earlier in the list (the
// baseline first). No variant adds a calibrated knob: the spec refuses a patch of a fitted
// parameter.
std::size_t pick_default_variant(const std::vector<VariantResult>& variants);

// baseline: the validation of the scenarios as they are (its cells are the baseline's).
HypothesesResult run_hypotheses(const ValidationSpec& spec, const std::vector<ValidationColumn>& columns,
                                const ValidationResult& baseline, std::size_t samples, int jobs,
                                const ValidationProgress& progress);

nlohmann::json hypotheses_to_json(const ValidationSpec& spec, const HypothesesResult& r);
std::string hypotheses_to_markdown(const ValidationSpec& spec, const HypothesesResult& r);
// A few lines for validation.md: the default and each variant's count, pointing to hypotheses.md.
std::string hypotheses_summary_markdown(const HypothesesResult& r);

}  // namespace magnav::experiments
