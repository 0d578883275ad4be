// A scenario: the robot (plant, motors, sensors, timing, firmware parameters), the track,
// the environment, the seed and when a run ends. Loaded from JSON with validation; every
// number carries its unit in its key.
//
// Resolution: a scenario names its robot and track files (paths relative to itself);
// "overrides" are merged into the robot. The resolved document, with the robot inlined, is
// what sweeps address with paths such as "robot.firmware.steering.kp_mm_s_per_mm".
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/track.hpp"
#include "firmware/params.hpp"
#include "sim/hall_model.hpp"
#include "sim/imu_model.hpp"
#include "sim/ir_model.hpp"
#include "sim/plant.hpp"
#include "sim/scheduler.hpp"
#include "sim/stepper.hpp"
#include "sim/strip_field.hpp"

namespace magnav::sim {

// Where the sensors sit on the chassis (physical truth; the firmware has its own belief).
struct SensorGeometry {
  double lookahead_mm = 80.0;      // active sensor array ahead of the axle
  double mount_height_mm = 7.0;    // above the floor, upright
  int hall_channels = 5;
  double hall_positions_mm[fw::kMaxHallChannels] = {18, 9, 0, -9, -18};
  double ir_positions_mm[2] = {6.5, -6.5};
};

struct RobotModel {
  std::string name;
  PlantParams plant;
  StepperParams stepper;
  SensorGeometry geometry;
  ImuParams imu;
  HallSensorParams hall;
  IrSensorParams ir;
  SchedulerParams scheduler;
  fw::FirmwareParams firmware;
  bool calibrate_hall = true;  // run the calibration pass before the run
};

struct EnvironmentParams {
  StripParams strip;                 // width comes from the track's line width
  bool light_zones_enabled = true;
  double light_zone_lux = -1.0;      // >= 0: override every zone's lux
  double ambient_lux = -1.0;         // >= 0: override the track's ambient
};

struct EndParams {
  double time_limit_s = 60.0;
  double lost_threshold_mm = 40.0;
  double lost_time_s = 0.5;
  double after_loss_s = 1.0;         // keep simulating this long after a loss
  double fall_deg = 45.0;
};

struct TraceParams {
  double start_s = 5.0;     // after release
  double duration_s = 0.2;
};

struct Scenario {
  std::string name;
  std::string source;       // file it came from
  std::string track_source;
  RobotModel robot;
  Track track;
  EnvironmentParams environment;
  EndParams end;
  TraceParams trace;
  uint64_t seed = 1;
  double physics_rate_hz = 500.0;  // converged: the metrics agree with 4 kHz (tests/test_sim_runs)
  double initial_pitch_sigma_deg = 0.3;
  double hold_time_max_s = 5.0;
  // Where the active sensor starts along the track: a little way onto the line, so that
  // the backward first move of a balancing start does not back the sensor off its end.
  double start_s_mm = 30.0;
};

// Loads a scenario file and inlines its robot (with overrides merged) and track path.
nlohmann::json resolve_scenario_file(const std::string& path);
// Builds a Scenario from a resolved document; `source` names it in errors.
Scenario scenario_from_resolved(const nlohmann::json& doc, const std::string& source);
Scenario load_scenario_file(const std::string& path);

// Deep merge: objects merge key by key, anything else replaces.
void merge_json(nlohmann::json& base, const nlohmann::json& patch);

}  // namespace magnav::sim
