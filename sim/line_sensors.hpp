// The line sensors as the navigation task samples them: the five SS49E + ADC channels over
// the strip's field, or the two TCRT5000 modules over the tape under the light, read at
// their mounting points for the body's current pose. Also the Hall array's bench
// calibration, through the firmware's own calibrator.
#pragma once

#include <cstdint>

#include "firmware/params.hpp"
#include "sim/hall_model.hpp"
#include "sim/ir_model.hpp"
#include "sim/robot_physics.hpp"
#include "sim/scenario.hpp"

namespace magnav::sim {

class LineSensors {
 public:
  // The robot's sensors over `layout`'s lines, the magnetic ones laid as `strip`. The
  // random streams of the sensor units: 2 for the Hall array, 3 and 4 for the IR modules.
  LineSensors(const RobotModel& robot, const StripParams& strip, const Track& layout, const Rng& rng);

  // Samples the active array at the body's pose: the Hall fields (converted later, when
  // the firmware reads its ADC) or the IR comparators.
  void sample(const RobotPhysics& physics, fw::Modality modality);
  void convert_hall(uint16_t* counts) { hall_.convert(counts); }
  uint32_t ir_bits() const { return ir_bits_; }

  // As on the bench: null readings away from the strip, then the array slid sideways
  // across it at the mounting height. Writes the calibration into `hall`; false if the
  // calibrator rejected it.
  bool calibrate_hall(fw::HallParams& hall);

 private:
  const SensorGeometry& geometry_;
  const StripParams strip_;
  const Track& layout_;
  HallArrayModel hall_;
  IrModuleModel ir_[2];
  uint32_t ir_bits_ = 0;
  // Each sensor's nearest track piece at its last sample (distance_to_centreline_mm).
  int hall_piece_[fw::kMaxHallChannels] = {};
  int ir_piece_[2] = {};
};

}  // namespace magnav::sim
