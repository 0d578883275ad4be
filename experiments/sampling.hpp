// Designs over the unit cube [0, 1)^k and what is read off them: Latin hypercube samples
// (each factor's range cut into n equal strata, one sample in each, the strata paired at
// random) and Morris's one-at-a-time trajectories with their elementary effects. A prior maps a unit coordinate to a
// parameter's value.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "sim/rng.hpp"

namespace magnav::experiments {

// n points, each with k coordinates in [0, 1): in every coordinate, exactly one point
// falls in each of the strata [j/n, (j+1)/n).
std::vector<std::vector<double>> latin_hypercube(std::size_t n, std::size_t k, sim::Rng rng);

// One Morris trajectory: k + 1 points on a grid of `levels` levels per factor, each after
// the first moving one factor (factor[i], in a random order) by +-delta, delta =
// levels / (2 (levels - 1)) (Morris 1991; Campolongo et al. 2007 for mu*).
struct MorrisTrajectory {
  std::vector<std::vector<double>> points;  // k + 1 points in [0, 1]^k
  std::vector<std::size_t> factor;          // k: the factor moved to reach points[i + 1]
  std::vector<double> step;                 // k: its signed change (+-delta)
};
std::vector<MorrisTrajectory> morris_trajectories(std::size_t r, std::size_t k, int levels, sim::Rng rng);

// Per factor over the trajectories: mu* (the mean |elementary effect|), sigma (their
// standard deviation) and how many effects entered (a step whose output is missing at
// either end is left out). An effect is the output's change per unit of the factor's
// coordinate, so mu* is in the output's units per the factor's whole range.
struct MorrisIndex {
  double mu_star = 0.0, mu = 0.0, sigma = 0.0;
  std::size_t effects = 0;
};
// y[t][i]: the output at trajectory t's point i (nullopt: missing).
std::vector<MorrisIndex> morris_indices(const std::vector<MorrisTrajectory>& design,
                                        const std::vector<std::vector<std::optional<double>>>& y, std::size_t k);

}  // namespace magnav::experiments
