#include "experiments/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace magnav::experiments {

namespace {

// Fisher-Yates with the run's own generator: the same permutation on every library.
void shuffle(std::vector<std::size_t>& v, sim::Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i));
    std::swap(v[i - 1], v[std::min(j, i - 1)]);
  }
}

}  // namespace

std::vector<std::vector<double>> latin_hypercube(std::size_t n, std::size_t k, sim::Rng rng) {
  std::vector<std::vector<double>> x(n, std::vector<double>(k));
  std::vector<std::size_t> strata(n);
  for (std::size_t f = 0; f < k; ++f) {
    std::iota(strata.begin(), strata.end(), 0);
    shuffle(strata, rng);
    for (std::size_t i = 0; i < n; ++i)
      x[i][f] = (static_cast<double>(strata[i]) + rng.uniform()) / static_cast<double>(n);
  }
  return x;
}

std::vector<MorrisTrajectory> morris_trajectories(std::size_t r, std::size_t k, int levels, sim::Rng rng) {
  const double delta = levels / (2.0 * (levels - 1));
  const double grid = 1.0 / (levels - 1);
  std::vector<MorrisTrajectory> out(r);
  for (MorrisTrajectory& t : out) {
    // A base point on the levels from which every factor can move by +delta or -delta.
    std::vector<double> x(k);
    for (double& v : x) v = grid * std::floor(rng.uniform() * levels);
    std::vector<std::size_t> order(k);
    std::iota(order.begin(), order.end(), 0);
    shuffle(order, rng);
    t.points.push_back(x);
    for (std::size_t f : order) {
      const double step = x[f] + delta <= 1.0 + 1e-12 ? delta : -delta;
      x[f] += step;
      t.points.push_back(x);
      t.factor.push_back(f);
      t.step.push_back(step);
    }
  }
  return out;
}

std::vector<MorrisIndex> morris_indices(const std::vector<MorrisTrajectory>& design,
                                        const std::vector<std::vector<std::optional<double>>>& y, std::size_t k) {
  std::vector<std::vector<double>> effects(k);
  for (std::size_t t = 0; t < design.size(); ++t) {
    for (std::size_t i = 0; i < design[t].factor.size(); ++i) {
      const auto& a = y[t][i];
      const auto& b = y[t][i + 1];
      if (!a || !b) continue;
      effects[design[t].factor[i]].push_back((*b - *a) / design[t].step[i]);
    }
  }
  std::vector<MorrisIndex> out(k);
  for (std::size_t f = 0; f < k; ++f) {
    const std::vector<double>& e = effects[f];
    MorrisIndex& m = out[f];
    m.effects = e.size();
    if (e.empty()) continue;
    double abs_sum = 0, sum = 0;
    for (double v : e) abs_sum += std::fabs(v), sum += v;
    m.mu_star = abs_sum / static_cast<double>(e.size());
    m.mu = sum / static_cast<double>(e.size());
    double ss = 0;
    for (double v : e) ss += (v - m.mu) * (v - m.mu);
    m.sigma = e.size() > 1 ? std::sqrt(ss / static_cast<double>(e.size() - 1)) : 0.0;
  }
  return out;
}

}  // namespace magnav::experiments
