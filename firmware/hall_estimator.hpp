// Lateral line position from the Hall array, as a weighted average of sensor positions
// (the paper's E_pos = sum(V_i x_i) / sum(V_i)), in two forms:
//  - raw: exactly as printed, with the sensor voltages as weights. SS49E outputs sit on
//    a Vcc/2 null, so every weight carries ~1.65 V and the estimate is compressed toward
//    the array's centre (by ~30x for this strip; see tests/firmware/test_firmware_estimators.cpp).
//  - calibrated: per sensor, w_i = max(0, (V_i - null_i) * gain_i - floor), with null and
//    gain from a calibration pass. This is what a working robot needs.
// Positions are in the robot frame, +left; the result is where the line is.
#pragma once

#include <cstdint>

#include "firmware/params.hpp"

namespace magnav::fw {

struct LineEstimate {
  float line_mm = 0.0f;   // line position in the robot frame, +left
  bool present = false;   // the line is under the array
  float strength = 0.0f;  // strongest calibrated reading (raw: sum of volts)
  // Calibrated mode: how many strips the array sees apart (readings that peak with a dip
  // between them); two at a fork or a merge.
  uint8_t peaks = 0;
};

// Which strip to follow where the array sees more than one: all of them averaged (the
// paper's formula), or the leftmost or rightmost peak alone (a fork's branch).
enum class Branch : int8_t { centre = 0, left = 1, right = -1 };

class HallEstimator {
 public:
  void configure(const HallParams& p) { p_ = p; }
  void follow(Branch b) { branch_ = b; }
  Branch following() const { return branch_; }
  // volts[i] for channel i (p.channels of them, in order across the array).
  LineEstimate update(const float* volts);
  int8_t last_side() const { return last_side_; }

 private:
  HallParams p_;
  Branch branch_ = Branch::centre;
  int8_t last_side_ = 0;  // +1 line last seen left of centre, -1 right
};

// Per-channel null and gain from a calibration pass: readings with the array away from
// the strip (null), and the reading of largest |V - null| while the array is swept across
// it (peak). Gain is 1 / (peak - null), signed, so either magnet polarity works.
class HallCalibrator {
 public:
  void start(int channels);
  void add_null_sample(const float* volts);
  void add_sweep_sample(const float* volts);
  // Writes null_v and gain_per_v; false when a channel never saw the strip.
  bool finish(HallParams& p) const;

 private:
  int channels_ = 0;
  int null_count_ = 0;
  float null_sum_[kMaxHallChannels] = {};
  float peak_dev_[kMaxHallChannels] = {};  // signed deviation of largest magnitude
  int sweep_count_ = 0;
};

}  // namespace magnav::fw
