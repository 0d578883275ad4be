// A scenario: the robot (plant, motors, sensors, timing, firmware parameters), the track,
// the environment, the seed and when a run ends. Every field is declared once, with its
// unit and range, in the scenario's field table (scenario_fields.cpp), the way the
// firmware declares its parameters; files are read through it and sweeps and tuning set
// fields through it by dotted path ("robot.firmware.steering.kp_mm_s_per_mm",
// "environment.light_zone_lux"), so a scenario is parsed once and then patched as a struct.
//
// Files: a scenario names its robot (a file, relative to itself, or an inline object) and
// its track file; "overrides" are applied to the robot after its file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/run_status.hpp"
#include "core/track.hpp"
#include "firmware/params.hpp"
#include "sim/floor_roughness.hpp"
#include "sim/hall_model.hpp"
#include "sim/imu_model.hpp"
#include "sim/ir_model.hpp"
#include "sim/plant.hpp"
#include "sim/scheduler.hpp"
#include "sim/stepper.hpp"
#include "sim/strip_field.hpp"
#include "sim/tag_reader.hpp"

namespace magnav::sim {

// Where the sensors sit on the chassis (physical truth; the firmware has its own belief).
struct SensorGeometry {
  double lookahead_mm = 80.0;    // active sensor array ahead of the axle
  double mount_height_mm = 7.0;  // above the floor, upright
  int hall_channels = 5;
  double hall_positions_mm[fw::kMaxHallChannels] = {18, 9, 0, -9, -18};
  double ir_positions_mm[2] = {6.5, -6.5};
};

struct RobotModel {
  std::string name = "robot";
  PlantParams plant;
  StepperParams stepper;
  SensorGeometry geometry;
  ImuParams imu;
  HallSensorParams hall;
  IrSensorParams ir;
  SchedulerParams scheduler;
  TagReaderParams tag_reader;  // reads the track's tags (when it has any)
  fw::FirmwareParams firmware;
  bool calibrate_hall = true;  // run the calibration pass before the run
};

struct EnvironmentParams {
  StripParams strip;                     // width_mm is not read: the strip as laid is Scenario::strip
  std::optional<double> strip_width_mm;  // unset: as wide as the track's line
  bool light_zones_enabled = true;
  std::optional<double> light_zone_lux;  // set: every zone's lux
  std::optional<double> ambient_lux;     // set: the track's ambient
  FloorParams floor;
};

struct EndParams {
  EndRule rule;  // line lost, fall: the rule the analysis applies
  double time_limit_s = 60.0;
  double after_loss_s = 1.0;  // keep simulating this long after a loss
  double after_end_s = 0.0;   // ... and this long after the sensor reaches the end
};

struct TraceParams {
  double start_s = 5.0;  // after release
  double duration_s = 0.2;
};

// A scenario as declared: its file's fields, the robot, the track as its file has it, the
// route. What is edited (set_scenario_value, sweeps, tuning, variants); compile_scenario
// turns it into the Scenario a run takes.
struct ScenarioSpec {
  std::string name = "scenario";
  std::string source;        // file it came from
  std::string track_source;  // the track file
  RobotModel robot;
  Track declared_track;  // as the track file declares it
  // On a track with junctions, the branches the run is to take (track_route.hpp), and the
  // tag where the route ends (0: at the line's end); past it nothing is scored.
  std::vector<std::string> route;
  int route_end_tag = 0;
  EnvironmentParams environment;
  EndParams end;
  TraceParams trace;
  uint64_t seed = 1;
  // The largest step: 5 ms (1 % more allowed for the scheduler's jitter), one step per
  // balance period; a navigation capture inside one reads the step's continuous extension
  // (robot_physics). Converged: with the STEP staircase integrated at its mean, the paper
  // runs' metrics agree with 4 kHz (tests/experiments/test_sim_runs).
  double physics_rate_hz = 200.0;
  double initial_pitch_sigma_deg = 0.3;
  double hold_time_max_s = 5.0;
  // Where the active sensor starts along the track: a little way onto the line, so that
  // the backward first move of a balancing start does not back the sensor off its end.
  double start_s_mm = 30.0;
};

// A compiled scenario: its spec and what follows from it, checked (the fields that
// constrain each other), as MuJoCo compiles its spec into a model. What a run takes; to
// change it, edit the spec and compile that.
struct Scenario {
  ScenarioSpec spec;  // as declared
  // The floor: every strip and tag of the track, the environment's light applied. The
  // sensor models see this.
  Track layout;
  // What the run follows and is scored along: the layout, or on a track with junctions
  // the route through them.
  Track track;
  // The strip as laid: the declared one, as wide as the track's line unless the spec says.
  StripParams strip;
};

// Where a value came from, for errors: "FILE: JSON_PATH: why" ("sweep.json: /grid/x/0: ...",
// or "`set` PATH=VALUE: ..." with an empty JSON path).
struct ValueSource {
  std::string file;
  std::string json_path;
};

// Reads a scenario file and everything it names; throws InputError naming the file that
// is wrong (the scenario, its robot file or its track file) and the JSON path.
ScenarioSpec load_scenario_spec_file(const std::string& path);
// The same from a document already read (a Python caller's dict): `path` names it in
// messages, and the files it names are found beside it.
ScenarioSpec scenario_spec_from_json(const nlohmann::json& doc, const std::string& path);
// The same, compiled.
Scenario load_scenario_file(const std::string& path);

// Derives what the run sees (the track's light, the route, the strip's width) and checks
// the fields that constrain each other. Throws InputError naming the scenario's file.
Scenario compile_scenario(const ScenarioSpec& spec);

// Sets the field at a dotted path to a JSON value, validated as a file's would be; an
// object sets every field under a group. "track" loads that track file. Compile the spec
// after the edits.
void set_scenario_value(ScenarioSpec& sc, const std::string& path, const nlohmann::json& value,
                        const ValueSource& where);

// "PATH=VALUE" (a command line's or a Python list's edit): VALUE as JSON where it parses
// (numbers, true/false, quoted text, arrays), else as the text itself ("error"). `label`
// names where it was given in messages: "LABEL PATH=VALUE: why".
void apply_scenario_assignment(ScenarioSpec& sc, const std::string& assignment, const std::string& label);

// The value of the field at a dotted path, or nullopt when no field has that path.
std::optional<nlohmann::json> scenario_value(const ScenarioSpec& sc, const std::string& path);

// Every field by its dotted path, the firmware's parameters, the track file and its
// layout: two scenarios with equal JSON run identically.
nlohmann::json scenario_to_json(const ScenarioSpec& sc);

}  // namespace magnav::sim
