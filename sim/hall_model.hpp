// The Hall array as the ESP32 sees it: each SS49E outputs null + S * B (ratiometric,
// S = 1.4 mV/G at 5 V scaled to the supply), with its own null and sensitivity drawn
// from the datasheet's spread, plus noise and saturation at the rails. The ESP32's ADC
// at 11 dB attenuation adds a chip-specific gain error (its reference varies 1.0-1.2 V),
// a bow of integral non-linearity, compression above ~2.45 V, noise and 12-bit clamping.
// Light has no effect on any of it.
#pragma once

#include <cstdint>

#include "firmware/params.hpp"
#include "sim/rng.hpp"

namespace magnav::sim {

struct HallSensorParams {
  double supply_v = 3.3;
  double sensitivity_mv_per_g_5v = 1.4;
  double sensitivity_spread = 0.10;  // sigma, relative
  double null_spread_v = 0.04;       // sigma
  double noise_v_rms = 0.008;        // per conversion, wiring included
  double adc_full_scale_v = 3.3;     // nominal counts-to-volts of the firmware
  double adc_gain_error_sigma = 0.05;
  double adc_inl_v = 0.006;
  double adc_knee_v = 2.45;
  double adc_noise_counts = 2.0;
  int adc_bits = 12;
};

class HallArrayModel {
 public:
  void init(const HallSensorParams& p, int channels, Rng rng);
  // Analog outputs for the field (gauss) at each sensor.
  void set_fields(const double* gauss);
  // One conversion of every channel, with fresh noise: the noise-free count plus both
  // noises referred to it (one normal a channel, see set_fields), rounded and clamped.
  void convert(uint16_t* counts);
  double output_v(int i) const { return analog_v_[i]; }
  int channels() const { return channels_; }

 private:
  HallSensorParams p_;
  Rng rng_;
  int channels_ = 0;
  double null_v_[fw::kMaxHallChannels] = {};
  double sens_v_per_g_[fw::kMaxHallChannels] = {};
  double analog_v_[fw::kMaxHallChannels] = {};
  double count_[fw::kMaxHallChannels] = {};        // noise-free conversion, counts
  double count_sigma_[fw::kMaxHallChannels] = {};  // both noises at the count, rms
  double adc_gain_ = 1.0;
};

}  // namespace magnav::sim
