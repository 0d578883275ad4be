#include "firmware/hall_estimator.hpp"

namespace magnav::fw {

namespace {

float absf(float v) { return v < 0.0f ? -v : v; }

// A strip reads as a peak of the normalised readings; two strips read as two peaks only
// with a dip between them below this share of the smaller (one strip's neighbours read
// ~0.1 of its peak at the paper's 9 mm pitch).
constexpr float kSeparatingDip = 0.5f;

// A local maximum of the normalised readings n: at least its left neighbour, above its
// right one, and at least `threshold`.
bool is_peak(const float* n, int32_t channels, int32_t i, float threshold) {
  const bool rises = i == 0 || n[i] >= n[i - 1];
  const bool falls = i + 1 == channels || n[i] > n[i + 1];
  return rises && falls && n[i] >= threshold;
}

// The peaks kept only where a dip separates them from the previous one. Returns how many;
// writes their channels into `at`.
int separated_peaks(const float* n, int32_t channels, float threshold, int* at) {
  int count = 0;
  for (int32_t i = 0; i < channels; ++i) {
    if (!is_peak(n, channels, i, threshold)) continue;
    if (count > 0) {
      const int prev = at[count - 1];
      float dip = n[prev];
      for (int32_t k = prev + 1; k < i; ++k) dip = n[k] < dip ? n[k] : dip;
      const float lower = n[prev] < n[i] ? n[prev] : n[i];
      if (dip >= kSeparatingDip * lower) {  // one broad peak: keep the stronger channel
        if (n[i] > n[prev]) at[count - 1] = i;
        continue;
      }
    }
    at[count++] = i;
  }
  return count;
}

}  // namespace

LineEstimate HallEstimator::update(const float* volts) {
  LineEstimate est;
  float sum_w = 0.0f, sum_wx = 0.0f, strongest = 0.0f;
  float normalised[kMaxHallChannels] = {}, weight[kMaxHallChannels] = {};
  const bool raw = p_.mode == static_cast<int32_t>(HallMode::raw);
  for (int32_t i = 0; i < p_.channels; ++i) {
    float w = 0.0f;
    if (raw) {
      w = volts[i];
    } else {
      float n = (volts[i] - p_.null_v[i]) * p_.gain_per_v[i];
      normalised[i] = n;
      strongest = n > strongest ? n : strongest;
      w = n - p_.noise_floor;
      w = w > 0.0f ? w : 0.0f;  // field return lobes and noise: clipped, not subtracted
    }
    weight[i] = w;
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
  int peak_at[kMaxHallChannels] = {};
  const int peaks = separated_peaks(normalised, p_.channels, p_.present_threshold, peak_at);
  est.peaks = static_cast<uint8_t>(peaks);
  if (est.present && branch_ != Branch::centre && peaks > 0) {
    // The branch's strip alone: the local maximum farthest to that side, and its two
    // neighbours. Any local maximum counts, not only separated ones: while a fork opens the
    // two strips read as one broad peak whose sides are already theirs.
    int chosen = peak_at[0];
    for (int32_t i = 0; i < p_.channels; ++i) {
      if (!is_peak(normalised, p_.channels, i, p_.present_threshold)) continue;
      const float x = p_.positions_mm[i], best = p_.positions_mm[chosen];
      if (branch_ == Branch::left ? x > best : x < best) chosen = i;
    }
    float w_sum = 0.0f, wx_sum = 0.0f;
    for (int32_t i = chosen - 1; i <= chosen + 1; ++i) {
      if (i < 0 || i >= p_.channels) continue;
      w_sum += weight[i];
      wx_sum += weight[i] * p_.positions_mm[i];
    }
    if (w_sum > 0.0f) sum_w = w_sum, sum_wx = wx_sum;
  }
  if (est.present) {
    est.line_mm = sum_wx / sum_w;
    // Remember the side only when clearly off centre, so a centred line keeps the memory.
    const float edge = absf(p_.positions_mm[0]) * 0.25f;
    if (est.line_mm > edge) last_side_ = 1;
    if (est.line_mm < -edge) last_side_ = -1;
  } else {
    // Lost: report the line just beyond the outermost sensor on the side it left by.
    float outer = 0.0f;
    for (int32_t i = 0; i < p_.channels; ++i)
      outer = absf(p_.positions_mm[i]) > outer ? absf(p_.positions_mm[i]) : outer;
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
