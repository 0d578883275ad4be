// A small deterministic random source: splitmix64 for uniform bits, the ziggurat method
// (Marsaglia & Tsang 2000, 128 layers) for normals. Unlike std::normal_distribution its
// sequence is fixed by this code alone, so a seed gives the same run on every standard
// library. The ziggurat takes one 64-bit draw and a table lookup for ~98.8 % of normals
// (no logarithm, no square root): the simulator draws a normal for every ADC conversion.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace magnav::sim {

// The ziggurat's layers for the standard normal density f(x) = exp(-x^2/2): 128 strips of
// equal area v, the base strip carrying the tail beyond r. Computed once, read-only.
struct ZigguratTable {
  static constexpr int kLayers = 128;
  static constexpr double kR = 3.442619855899;       // start of the tail
  static constexpr double kV = 9.91256303526217e-3;  // area of each layer
  std::array<double, kLayers + 1> x{};               // layer edges, x[0] = v / f(r) (virtual)
  std::array<double, kLayers> inner{};               // x[i+1] / x[i]: the layer's sure part

  ZigguratTable() {
    double f = std::exp(-0.5 * kR * kR);
    x[0] = kV / f;
    x[1] = kR;
    for (int i = 2; i < kLayers; ++i) {
      x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + f));
      f = std::exp(-0.5 * x[i] * x[i]);
    }
    x[kLayers] = 0.0;
    for (int i = 0; i < kLayers; ++i) inner[i] = x[i + 1] / x[i];
  }
  static const ZigguratTable& get() {
    static const ZigguratTable table;
    return table;
  }
};

class Rng {
 public:
  explicit Rng(uint64_t seed = 1) : state_(seed), zig_(&ZigguratTable::get()) {}
  uint64_t next_u64() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal(double mean = 0.0, double sigma = 1.0) { return mean + sigma * standard_normal(); }
  // An independent stream for one component, so that adding a sensor does not shift
  // every other random draw.
  Rng fork(uint64_t stream) const { return Rng(state_ ^ (0xD1B54A32D192ED03ull * (stream + 1))); }

 private:
  double standard_normal() {
    // One draw: the low 7 bits pick the layer, the top 53 a signed position in it; inside
    // the layer's sure part (~98.8 %) that is the normal.
    const ZigguratTable& z = *zig_;
    const uint64_t bits = next_u64();
    const int i = static_cast<int>(bits & (ZigguratTable::kLayers - 1));
    const double u = static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;  // [-1, 1)
    if (std::abs(u) < z.inner[i]) return u * z.x[i];
    return standard_normal_outside(i, u);
  }
  // The rest, out of line so that the common case stays small where it is inlined: the
  // wedge between the layer's sure part and the curve, accepted under the density, or the
  // tail beyond r, else a fresh draw.
  [[gnu::noinline]] double standard_normal_outside(int i, double u) {
    const ZigguratTable& z = *zig_;
    for (;;) {
      if (i == 0) return tail(u < 0.0);
      const double x = u * z.x[i];
      const double f_outer = std::exp(-0.5 * (z.x[i] * z.x[i] - x * x));
      const double f_inner = std::exp(-0.5 * (z.x[i + 1] * z.x[i + 1] - x * x));
      if (f_inner + uniform() * (f_outer - f_inner) < 1.0) return x;
      const uint64_t bits = next_u64();
      i = static_cast<int>(bits & (ZigguratTable::kLayers - 1));
      u = static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;
      if (std::abs(u) < z.inner[i]) return u * z.x[i];
    }
  }
  // Beyond r: Marsaglia's exponential rejection for the normal tail.
  double tail(bool negative) {
    double a = 0.0, b = 0.0;
    do {
      a = std::log(1.0 - uniform()) / ZigguratTable::kR;  // 1 - u in (0, 1]: no log(0)
      b = std::log(1.0 - uniform());
    } while (-2.0 * b < a * a);
    return negative ? a - ZigguratTable::kR : ZigguratTable::kR - a;
  }

  uint64_t state_;
  const ZigguratTable* zig_;  // looked up once: the function-local static's guard is not free
};

}  // namespace magnav::sim
