// Bounds on a number, each present one a condition it must meet: what a JSON reader checks
// a value against, and what an option table declares for the CLI and Python alike.
#pragma once

#include <optional>

namespace magnav {

struct Bounds {
  std::optional<double> gt = std::nullopt, ge = std::nullopt, lt = std::nullopt, le = std::nullopt;
  static constexpr Bounds positive() { return {.gt = 0.0}; }
  static constexpr Bounds non_negative() { return {.ge = 0.0}; }
  static constexpr Bounds closed(double lo, double hi) { return {.ge = lo, .le = hi}; }
};

}  // namespace magnav
