#include "sim/ir_model.hpp"

#include <algorithm>
#include <cmath>

namespace magnav::sim {

double tape_coverage(double u, double w, double sigma) {
  const double k = 1.0 / (std::sqrt(2.0) * sigma);
  return 0.5 * (std::erf((w / 2 - u) * k) + std::erf((w / 2 + u) * k));
}

void IrModuleModel::init(const IrSensorParams& p, Rng rng) {
  p_ = p;
  rng_ = rng;
  threshold_v_ = p.threshold_v + rng_.normal(0.0, p.threshold_spread_v);
}

bool IrModuleModel::update(double lateral_mm, double tape_width_mm, double lux) {
  const double c = tape_coverage(lateral_mm, tape_width_mm, p_.footprint_sigma_mm);
  const double reflectance = c * p_.tape_reflectance + (1.0 - c) * p_.floor_reflectance;
  const double led = p_.white_current_ma * reflectance / p_.floor_reflectance;
  const double klux = lux / 1000.0;
  const double ambient =
      klux * (p_.ambient_direct_ma_per_klux + p_.ambient_reflected_ma_per_klux * reflectance / p_.floor_reflectance);
  const double v = p_.supply_v - (led + ambient) * p_.pullup_kohm + rng_.normal(0.0, p_.noise_v_rms);
  node_v_ = std::clamp(v, p_.vce_sat_v, p_.supply_v);
  // Hysteresis: once on the line, the node must fall a little further to leave it.
  const double th = output_ ? threshold_v_ - p_.hysteresis_v / 2 : threshold_v_ + p_.hysteresis_v / 2;
  output_ = node_v_ > th;
  return output_;
}

}  // namespace magnav::sim
