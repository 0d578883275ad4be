// A small deterministic random source: splitmix64 for uniform bits, Marsaglia's polar
// method for normals (Box-Muller without the sine and cosine; both values are used).
// Unlike std::normal_distribution its sequence is fixed by this code alone, so a seed
// gives the same run on every standard library.
#pragma once

#include <cmath>
#include <cstdint>

namespace magnav::sim {

class Rng {
 public:
  explicit Rng(uint64_t seed = 1) : state_(seed) {}
  uint64_t next_u64() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal(double mean = 0.0, double sigma = 1.0) {
    if (has_spare_) {
      has_spare_ = false;
      return mean + sigma * spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return mean + sigma * u * f;
  }
  // An independent stream for one component, so that adding a sensor does not shift
  // every other random draw.
  Rng fork(uint64_t stream) const { return Rng(state_ ^ (0xD1B54A32D192ED03ull * (stream + 1))); }

 private:
  uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace magnav::sim
