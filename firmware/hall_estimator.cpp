#include "firmware/hall_estimator.hpp"

namespace magnav::fw {

namespace {
float absf(float v) { return v < 0.0f ? -v : v; }
}  // namespace

LineEstimate HallEstimator::update(const float* volts) {
  LineEstimate est;
  float sum_w = 0.0f, sum_wx = 0.0f, strongest = 0.0f;
  const bool raw = p_.mode == static_cast<int32_t>(HallMode::raw);
  for (int32_t i = 0; i < p_.channels; ++i) {
    float w = 0.0f;
    if (raw) {
      w = volts[i];
    } else {
      float n = (volts[i] - p_.null_v[i]) * p_.gain_per_v[i];
      strongest = n > strongest ? n : strongest;
      w = n - p_.noise_floor;
      w = w > 0.0f ? w : 0.0f;  // field return lobes and noise: clipped, not subtracted
    }
    sum_w += w;
    sum_wx += w * p_.positions_mm[i];
  }
  if (raw) {
    // The printed formula has no notion of absence; it always yields a position.
    est.present = sum_w > 0.0f;
    est.strength = sum_w;
    est.line_mm = sum_w > 0.0f ? sum_wx / sum_w : 0.0f;
    return est;
  }
  est.strength = strongest;
  est.present = strongest >= p_.present_threshold && sum_w > 0.0f;
  if (est.present) {
    est.line_mm = sum_wx / sum_w;
    // Remember the side only when clearly off centre, so a centred line keeps the memory.
    const float edge = absf(p_.positions_mm[0]) * 0.25f;
    if (est.line_mm > edge) last_side_ = 1;
    if (est.line_mm < -edge) last_side_ = -1;
  } else {
    // Lost: report the line just beyond the outermost sensor on the side it left by.
    float outer = 0.0f;
    for (int32_t i = 0; i < p_.channels; ++i) outer = absf(p_.positions_mm[i]) > outer ? absf(p_.positions_mm[i]) : outer;
    est.line_mm = static_cast<float>(last_side_) * (outer + 5.0f);
  }
  return est;
}

void HallCalibrator::start(int channels) {
  channels_ = channels;
  null_count_ = 0;
  sweep_count_ = 0;
  for (int i = 0; i < kMaxHallChannels; ++i) null_sum_[i] = peak_dev_[i] = 0.0f;
}

void HallCalibrator::add_null_sample(const float* volts) {
  for (int i = 0; i < channels_; ++i) null_sum_[i] += volts[i];
  ++null_count_;
}

void HallCalibrator::add_sweep_sample(const float* volts) {
  for (int i = 0; i < channels_; ++i) {
    float null = null_count_ > 0 ? null_sum_[i] / static_cast<float>(null_count_) : 0.0f;
    float dev = volts[i] - null;
    if (absf(dev) > absf(peak_dev_[i])) peak_dev_[i] = dev;
  }
  ++sweep_count_;
}

bool HallCalibrator::finish(HallParams& p) const {
  if (null_count_ == 0 || sweep_count_ == 0) return false;
  bool ok = true;
  for (int i = 0; i < channels_; ++i) {
    p.null_v[i] = null_sum_[i] / static_cast<float>(null_count_);
    if (absf(peak_dev_[i]) < 1e-3f) {  // under a millivolt: this sensor never saw the strip
      ok = false;
      p.gain_per_v[i] = 0.0f;
    } else {
      p.gain_per_v[i] = 1.0f / peak_dev_[i];
    }
  }
  return ok;
}

}  // namespace magnav::fw
