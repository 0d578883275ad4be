// `magnav validate`: the paper's Table I as a prediction with uncertainty. Parameter sets
// are drawn from the priors by Latin hypercube, one seed each (the seed draws the sensor
// noise, the unit-to-unit spreads and the floor), and run through the sweep engine for
// every column; each cell gets the median and the 90 % interval over the sets. Morris
// trajectories (plus one step of the seed alone, the noise floor) say which parameter
// moves which cell. The other channel and other window rules are reported beside.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "experiments/sampling.hpp"
#include "experiments/validation_spec.hpp"
#include "sim/scenario.hpp"

namespace magnav::experiments {

// A cell's distribution over runs: median, 5th and 95th percentiles; a status cell's value
// is 1 for a run that ended as the paper's did, else 0, and its share is their mean.
struct CellBand {
  std::size_t runs = 0;  // runs that gave the cell a value
  // runs that did not: they fell or lost the line before the window, or the event ran past
  // the window's end (a corner's decay, its swing back: analysis's ErrorStats)
  std::size_t missing = 0;
  double median = 0, p05 = 0, p95 = 0;
  std::optional<double> share;  // status cells: the share of runs that ended as the paper's
  // A band over fewer than half the sets is no band of the model: what those few share
  // (a faster decay, a run that got that far) chose them. Such a cell is not measurable.
  bool measurable() const { return runs > missing; }
};

struct CellResult {
  ValidationCell cell;
  std::optional<Channel> channel;        // the column's declared channel (none for a run-wide metric)
  CellBand band;                         // over the parameter sets
  std::string verdict;                   // where the paper's value lies against the band
  std::optional<Channel> other_channel;  // none when the cell is run-wide
  std::optional<CellBand> other;         // the same sets scored on the other channel
  CellBand nominal;                      // the nominal parameters over the alternative seeds, declared windows
  std::vector<CellBand> windows;         // the same runs under each WindowAlternative
  std::vector<MorrisIndex> sensitivity;  // per parameter
  MorrisIndex seed_noise;                // the seed changed alone: how far the noise moves the cell
  // A band wider than ±30 % of its median, and what makes it so: the cell over the sets whose
  // run ended as the paper's did (a lost run mixed with completed ones), and over the sets
  // with the parameter that moves it most in the middle third of its prior.
  bool wide = false;
  std::optional<CellBand> ended_as_paper;
  std::optional<CellBand> dominant_middle;
  std::optional<std::size_t> dominant;  // that parameter
  // The sets above the band's 90th percentile: the parameter whose place in its prior (0 to
  // 1) departs most from the middle among them, and that place (their mean): what the
  // band's upper tail is made of.
  std::optional<std::size_t> tail_parameter;
  double tail_place = 0.5;
};

// Whether the paper's value agrees with the band: a value inside the 90 % band, a bound on
// the paper's side of the median, a status in at least 95 % of the sets. A cell with no
// paper value never agrees.
bool paper_inside(const ValidationCell& c, const CellBand& b);
// Wider than ±30 % of the median: a band that says little of the cell.
bool band_is_wide(const CellBand& b);

struct ValidationResult {
  std::vector<ValidationColumn> columns;
  std::vector<double> nominal;  // per parameter: the scenario's own value
  // Per provenance entry, its value as JSON text: the one value every column's scenario holds,
  // or an object of each column's where they differ ({"ir": 0, "magnetic": 50}).
  std::vector<std::string> provenance_values;
  std::vector<std::vector<double>> sample_values;                // [sample][parameter]
  std::vector<std::vector<std::optional<double>>> sample_cells;  // [sample][cell]
  std::vector<CellResult> cells;
  std::size_t runs = 0;
  std::size_t morris_trajectories = 0;  // as run (the spec's unless overridden)
};

using ValidationProgress = std::function<void(const std::string& stage, std::size_t done, std::size_t total)>;

// The columns' scenarios as a variant has them (its patch applied where it applies; none:
// as they are).
std::vector<sim::Scenario> variant_scenarios(const ValidationSpec& spec, const std::vector<ValidationColumn>& columns,
                                             const Hypothesis* variant);

// samples and trajectories override the spec's when non-zero. bands_only: the bands over the
// parameter sets alone (no Morris screening, no alternatives), for a variant.
ValidationResult run_validation(const ValidationSpec& spec, const std::vector<ValidationColumn>& columns,
                                std::size_t samples, std::size_t trajectories, int jobs,
                                const ValidationProgress& progress, const Hypothesis* variant = nullptr,
                                bool bands_only = false);

}  // namespace magnav::experiments
