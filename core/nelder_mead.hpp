// Derivative-free minimisation in a box: Nelder–Mead on the unit cube the box maps to,
// every trial point projected back into the box. Made for noisy-but-repeatable objectives
// such as a controller scored on fixed seeds, where gradients are not available and each
// evaluation costs whole simulations. Deterministic: no randomness, the same inputs give
// the same sequence of evaluations.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace magnav {

struct NelderMeadOptions {
  int max_evaluations = 60;
  double initial_step = 0.25;  // the first simplex's edge, as a share of each bound's width
  double f_tolerance = 1e-6;   // stop when the simplex's best and worst differ by less
  double x_tolerance = 1e-3;   // ... or its largest edge (unit cube) is shorter
};

struct NelderMeadEvaluation {
  std::vector<double> x;
  double f = 0;
};

struct NelderMeadResult {
  std::vector<double> x;  // best point found
  double f = 0;
  int evaluations = 0;                        // distinct points evaluated (repeats are served from a cache)
  std::vector<NelderMeadEvaluation> history;  // in evaluation order
  std::string stop_reason;                    // "f_tolerance", "x_tolerance" or "max_evaluations"
};

using Objective = std::function<double(const std::vector<double>&)>;

// Minimises f over lo <= x <= hi from x0 (clamped into the box). Bounds must satisfy
// lo < hi in every coordinate; a non-finite f counts as +infinity.
NelderMeadResult minimize_nelder_mead(const Objective& f, std::vector<double> x0, const std::vector<double>& lo,
                                      const std::vector<double>& hi, const NelderMeadOptions& options = {});

}  // namespace magnav
