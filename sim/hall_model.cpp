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
  }
  adc_gain_ = 1.0 + rng_.normal(0.0, p.adc_gain_error_sigma);
  const double no_field[fw::kMaxHallChannels] = {};
  set_fields(no_field);
}

void HallArrayModel::set_fields(const double* gauss) {
  const double max_count = static_cast<double>((1 << p_.adc_bits) - 1);
  const double inv_full_scale = 1.0 / p_.adc_full_scale_v, counts_per_v = inv_full_scale * max_count * adc_gain_;
  for (int i = 0; i < channels_; ++i) {
    // The output swings to about 0.2 V of either rail.
    const double v_in = std::clamp(null_v_[i] + sens_v_per_g_[i] * gauss[i], 0.2, p_.supply_v - 0.2);
    analog_v_[i] = v_in;
    // The ADC's transfer: INL, a bow that is zero at the ends of the range and largest
    // mid-scale; above the knee the 11 dB range compresses.
    const double x = std::clamp(v_in * inv_full_scale, 0.0, 1.0);
    double v = v_in + p_.adc_inl_v * 4.0 * x * (1.0 - x);
    double slope = 1.0 + (x > 0.0 && x < 1.0 ? p_.adc_inl_v * 4.0 * (1.0 - 2.0 * x) * inv_full_scale : 0.0);
    if (v > p_.adc_knee_v) v = p_.adc_knee_v + 0.35 * (v - p_.adc_knee_v), slope *= 0.35;
    count_[i] = v * counts_per_v;
    // The sensor's noise goes through the transfer at its local slope (its curvature over
    // 8 mV is below a thousandth of a count; only within a noise width of the knee does the
    // slope change under it), the converter's own adds after: independent normals, one sum.
    const double analog_counts = p_.noise_v_rms * slope * counts_per_v;
    count_sigma_[i] = std::sqrt(analog_counts * analog_counts + p_.adc_noise_counts * p_.adc_noise_counts);
  }
}

void HallArrayModel::convert(uint16_t* counts) {
  const double max_count = static_cast<double>((1 << p_.adc_bits) - 1);
  for (int i = 0; i < channels_; ++i) {
    const double c = std::clamp(count_[i] + count_sigma_[i] * rng_.normal(), 0.0, max_count);
    counts[i] = static_cast<uint16_t>(c + 0.5);  // to the nearest count (c >= 0: truncation is floor)
  }
}

}  // namespace magnav::sim
