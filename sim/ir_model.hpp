// A TCRT5000 + LM393 module. The phototransistor current is the LED's light reflected
// from the floor under its footprint (black tape reflects little) plus ambient light:
// reflected from the surface, and leaking straight in (the daylight filter passes part of
// a spotlight's near-IR, and glossy vinyl tape mirrors it). Through the 10 kOhm pull-up
// the analog node falls as current rises and sits at V_CE(sat) once the current exceeds
// (Vcc - Vsat) / R_L: then tape and floor look the same. The comparator (threshold set by
// the module's potentiometer, small hysteresis) reports "line" while the node is above it.
#pragma once

#include "sim/rng.hpp"

namespace magnav::sim {

struct IrSensorParams {
  double footprint_sigma_mm = 2.0;  // Gaussian spot seen at the mounting height
  double white_current_ma = 0.25;   // LED light back from the light floor
  double floor_reflectance = 0.60;  // at 950 nm
  double tape_reflectance = 0.05;
  double ambient_direct_ma_per_klux = 0.0115;
  double ambient_reflected_ma_per_klux = 0.004;  // off the light floor; scales with reflectance
  double pullup_kohm = 10.0;
  double supply_v = 3.3;
  double vce_sat_v = 0.2;
  double threshold_v = 1.95;
  double threshold_spread_v = 0.08;  // potentiometer setting, module to module
  double hysteresis_v = 0.02;
  double noise_v_rms = 0.01;
};

class IrModuleModel {
 public:
  void init(const IrSensorParams& p, Rng rng);
  // lateral_mm: distance of the module's spot centre from the tape's centreline.
  // Returns the comparator output: true = "on the line" (node above threshold).
  bool update(double lateral_mm, double tape_width_mm, double lux);
  double node_v() const { return node_v_; }

 private:
  IrSensorParams p_;
  Rng rng_;
  double threshold_v_ = 1.95;
  double node_v_ = 0.0;
  bool output_ = false;
};

// Fraction of a Gaussian spot (sigma) centred u from a strip's centre that lies on it.
double tape_coverage(double u_mm, double width_mm, double sigma_mm);

}  // namespace magnav::sim
