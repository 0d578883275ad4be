// Two digital IR modules (TCRT5000 + LM393) placed inside the line's width: both on the
// black line means centred (state 0); only the left one on it means the line lies to the
// left (+1); only the right one, -1; neither, the line is lost and the state holds
// toward the side it was last seen on. States are in the same sense as line_mm: +left.
#pragma once

#include <cstdint>

#include "firmware/hall_estimator.hpp"
#include "firmware/params.hpp"

namespace magnav::fw {

class IrEstimator {
 public:
  void configure(const IrParams& p) { p_ = p; }
  // `inputs` bit 0 = left module, bit 1 = right module.
  LineEstimate update(uint32_t inputs);
  int8_t state() const { return state_; }

 private:
  IrParams p_;
  int8_t state_ = 0;
  int8_t last_side_ = 0;
};

}  // namespace magnav::fw
