#include "sim/hall_model.hpp"

#include <algorithm>
#include <cmath>

namespace magnav::sim {

void HallArrayModel::init(const HallSensorParams& p, int channels, Rng rng) {
  p_ = p;
  rng_ = rng;
  channels_ = channels;
  const double s_nominal = p.sensitivity_mv_per_g_5v * 1e-3 * p.supply_v / 5.0;
  for (int i = 0; i < channels; ++i) {
    null_v_[i] = p.supply_v / 2.0 + rng_.normal(0.0, p.null_spread_v);
    sens_v_per_g_[i] = s_nominal * (1.0 + rng_.normal(0.0, p.sensitivity_spread));
    analog_v_[i] = null_v_[i];
  }
  adc_gain_ = 1.0 + rng_.normal(0.0, p.adc_gain_error_sigma);
}

void HallArrayModel::set_fields(const double* gauss) {
  for (int i = 0; i < channels_; ++i) {
    // The output swings to about 0.2 V of either rail.
    analog_v_[i] = std::clamp(null_v_[i] + sens_v_per_g_[i] * gauss[i], 0.2, p_.supply_v - 0.2);
  }
}

void HallArrayModel::convert(uint16_t* counts) {
  const double max_count = static_cast<double>((1 << p_.adc_bits) - 1);
  const double inv_full_scale = 1.0 / p_.adc_full_scale_v, counts_per_v = inv_full_scale * max_count * adc_gain_;
  for (int i = 0; i < channels_; ++i) {
    double v = analog_v_[i] + rng_.normal(0.0, p_.noise_v_rms);
    // INL: a bow that is zero at the ends of the range and largest mid-scale.
    const double x = std::clamp(v * inv_full_scale, 0.0, 1.0);
    v += p_.adc_inl_v * 4.0 * x * (1.0 - x);
    // Above the knee the 11 dB range compresses.
    if (v > p_.adc_knee_v) v = p_.adc_knee_v + 0.35 * (v - p_.adc_knee_v);
    const double c = std::clamp(v * counts_per_v + rng_.normal(0.0, p_.adc_noise_counts), 0.0, max_count);
    counts[i] = static_cast<uint16_t>(c + 0.5);  // to the nearest count (c >= 0: truncation is floor)
  }
}

}  // namespace magnav::sim
