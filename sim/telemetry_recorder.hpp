// The telemetry of a run: one row per balance tick after release, the firmware's own
// record (what a real robot's serial log holds) beside the ground truth, in the columns
// of core/telemetry.hpp.
//
// Values are recorded at four decimals, far below any sensor's resolution: the table in
// memory is then exactly what telemetry.csv holds, so analysing the file later gives the
// same numbers as analysing the run in memory (and the file is a quarter of the size).
#pragma once

#include "core/telemetry.hpp"
#include "firmware/hal.hpp"
#include "sim/ground_truth.hpp"

namespace magnav::sim {

class TelemetryRecorder {
 public:
  // Room for expected_rows rows up front: no regrowth (and its copies) during the run.
  explicit TelemetryRecorder(std::size_t expected_rows = 0);
  // One row: t_s after release, the firmware's record, the truth, the full steps the two
  // motors have slipped.
  void record(double t_s, const fw::TelemetryRecord& r, const Truth& truth, double steps_lost);
  const TelemetryTable& table() const { return table_; }
  TelemetryTable take() { return std::move(table_); }

 private:
  TelemetryTable table_;
};

}  // namespace magnav::sim
