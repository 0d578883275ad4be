// Scenario files through the declared field table: values land where they belong, every
// error names the file that is wrong and the JSON path, and edits by path are checked as
// a file's would be.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_fields.hpp"
#include "tests/support/test_support.hpp"

namespace magnav::sim {
namespace {

std::string paper(const char* name) { return test::source_path(std::string("scenarios/") + name); }

// The message of the InputError `fn` throws, or "" when it throws none.
template <class Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ThePaperScenarioTakesItsRobotFileItsOverridesAndItsTrack) {
  const Scenario ir = load_scenario_file(paper("paper-ir.json"));
  EXPECT_EQ(ir.spec.name, "paper-ir");
  EXPECT_EQ(ir.spec.robot.firmware.modality, static_cast<int32_t>(fw::Modality::ir));  // the override
  EXPECT_DOUBLE_EQ(ir.spec.robot.geometry.ir_positions_mm[0], 6.0);                    // the robot file
  EXPECT_EQ(ir.spec.robot.firmware.steering.kp_mm_s_per_mm,
            static_cast<float>(test::robot_file_kp()));  // the robot file
  EXPECT_NEAR(ir.track.length_mm, 2742, 0.5);
  EXPECT_EQ(ir.spec.seed, 1u);
  // The strip is as wide as the line unless the scenario says otherwise.
  EXPECT_DOUBLE_EQ(ir.strip.width_mm, ir.track.line_width_mm);
}

class ScenarioFiles : public ::testing::Test {
 protected:
  std::string track = test::source_path("scenarios/tracks/paper.json");
  test::TempDir dir;
  std::string scenario(const std::string& robot, const std::string& extra = "") {
    return dir.write("s.json", R"({"robot": )" + robot + R"(, "track": ")" + track + R"(", "seed": 1)" + extra + "}");
  }
};

TEST_F(ScenarioFiles, AnErrorInTheRobotFileNamesTheRobotFileAndItsOwnPath) {
  const std::string robot = dir.write("r.json", R"({"plant": {"body_mass_kg": -1}})");
  EXPECT_EQ(error_of([&] { load_scenario_file(scenario("\"r.json\"")); }),
            robot + ": /plant/body_mass_kg: must be > 0 (got -1)");
  dir.write("r.json", R"({"firmware": {"steering": {"kp": 1}}})");
  EXPECT_EQ(error_of([&] { load_scenario_file(scenario("\"r.json\"")); }),
            robot + ": /firmware/steering/kp: unknown key");
  dir.write("r.json", R"({"geometry": {"hall_positions_mm": [1, 2]}})");
  EXPECT_EQ(error_of([&] { load_scenario_file(scenario("\"r.json\"")); }),
            robot + ": /geometry/hall_positions_mm: expected 5 values (mm, +left)");
}

TEST_F(ScenarioFiles, AnErrorInTheScenarioNamesTheScenarioAndItsPath) {
  dir.write("r.json", "{}");
  const std::string s = dir.file("s.json");
  EXPECT_EQ(
      error_of([&] { load_scenario_file(scenario("\"r.json\"", R"(, "overrides": {"plant": {"bodymass": 1}})")); }),
      s + ": /overrides/plant/bodymass: unknown key");
  EXPECT_EQ(error_of([&] { load_scenario_file(scenario(R"({"imu": {"dlpf_hz": "fast"}})")); }),
            s + ": /robot/imu/dlpf_hz: expected a number, got a string");
  EXPECT_EQ(error_of([&] { load_scenario_file(scenario("{}", R"(, "environment": {"strip": {"width_mm": 0}})")); }),
            s + ": /environment/strip/width_mm: must be > 0 (got 0)");
  EXPECT_EQ(error_of([&] { load_scenario_file(scenario("{}", R"(, "end": {"lost_time_s": -1})")); }),
            s + ": /end/lost_time_s: must be >= 0 (got -1)");
  EXPECT_EQ(error_of([&] { load_scenario_file(scenario("{}", R"(, "trace": 3)")); }),
            s + ": /trace: expected an object, got a number");
  EXPECT_EQ(error_of([&] { load_scenario_file(scenario("{}", R"(, "sed": 1)")); }), s + ": /sed: unknown key");
  EXPECT_EQ(error_of([&] { load_scenario_file(scenario("3")); }),
            s + ": /robot: expected a robot file name or an object, got a number");
  EXPECT_EQ(error_of([&] { load_scenario_file(dir.write("t.json", R"({"robot": {}, "seed": 1})")); }),
            dir.file("t.json") + ": /track: missing required key");
  EXPECT_EQ(error_of([&] {
              load_scenario_file(dir.write("t.json", R"({"robot": {}, "track": ")" + track + R"(", "seed": "one"})"));
            }),
            dir.file("t.json") + ": /seed: expected an integer, got a string");
  // A missing robot file: its own name in the message.
  EXPECT_NE(error_of([&] { load_scenario_file(scenario("\"nowhere.json\"")); }).find("nowhere.json"),
            std::string::npos);
  // Fields that constrain each other.
  EXPECT_EQ(error_of([&] {
              load_scenario_file(scenario(R"({"geometry": {"hall_channels": 3, "hall_positions_mm": [9, 0, -9]}})"));
            }),
            s + ": /robot/firmware/hall/channels: 5 channels, but the geometry has 3");
  EXPECT_EQ(error_of([&] { load_scenario_file(scenario("{}", R"(, "start_s_mm": 5000)")); }),
            s + ": /start_s_mm: must lie on the track (shorter than its length)");
}

TEST(Scenario, EditsByPathAreCheckedLikeTheFileAndNameWhereTheValueCameFrom) {
  ScenarioSpec sc = load_scenario_spec_file(paper("paper-magnetic.json"));
  const ValueSource at{"sweep.json", "/grid/x/0"};
  set_scenario_value(sc, "robot.firmware.steering.kp_mm_s_per_mm", 30, at);
  EXPECT_EQ(sc.robot.firmware.steering.kp_mm_s_per_mm, 30.0f);
  set_scenario_value(sc, "robot.geometry.ir_positions_mm", nlohmann::json::array({5.5, -5.5}), at);
  EXPECT_DOUBLE_EQ(sc.robot.geometry.ir_positions_mm[1], -5.5);
  set_scenario_value(sc, "robot.plant", nlohmann::json::parse(R"({"body_mass_kg": 2, "_note": "a comment"})"), at);
  EXPECT_DOUBLE_EQ(sc.robot.plant.body_mass_kg, 2.0);
  EXPECT_EQ(error_of([&] { set_scenario_value(sc, "robot.firmware.steering.kpp", 1, at); }),
            "sweep.json: /grid/x/0: unknown key");
  EXPECT_EQ(error_of([&] { set_scenario_value(sc, "robot.plant.mass", 1, at); }), "sweep.json: /grid/x/0: unknown key");
  EXPECT_EQ(error_of([&] { set_scenario_value(sc, "robot.plant.wheel_radius_m", 42, at); }),
            "sweep.json: /grid/x/0: must be <= 0.5 (got 42)");
  EXPECT_EQ(error_of([&] {
              set_scenario_value(sc, "robot.firmware.steering.schedule", "sometimes", {"--set x", ""});
            }),
            "--set x: must be one of fixed|error|speed (got \"sometimes\")");
  EXPECT_EQ(error_of([&] {
              set_scenario_value(sc, "robot.geometry.ir_positions_mm", nlohmann::json::array({1, "a"}), at);
            }),
            "sweep.json: /grid/x/0/1: expected a number, got a string");
  // Reading back by path: fields, firmware parameters, the track.
  EXPECT_EQ(*scenario_value(sc, "robot.firmware.steering.kp_mm_s_per_mm"), 30.0);
  EXPECT_EQ(*scenario_value(sc, "robot.name"), sc.robot.name);
  EXPECT_EQ(*scenario_value(sc, "track"), sc.track_source);
  EXPECT_FALSE(scenario_value(sc, "robot.plant.mass").has_value());
}

TEST(Scenario, EveryDeclaredFieldReadsBackWhatWasSet) {
  ScenarioSpec sc = load_scenario_spec_file(paper("paper-magnetic.json"));
  int checked = 0;
  for (const ScenarioField& f : scenario_fields()) {
    nlohmann::json v;
    const FieldKind kind = field_kind(f);
    if (kind == FieldKind::real) {
      const double lo = f.bounds.ge ? *f.bounds.ge : f.bounds.gt ? *f.bounds.gt + 1 : 1.0;
      const double hi = f.bounds.le ? *f.bounds.le : lo + 10;
      v = lo + 0.37 * (hi - lo);
    } else if (kind == FieldKind::integer || kind == FieldKind::unsigned64) {
      v = static_cast<long long>(*f.bounds.ge) + 2;
    } else if (kind == FieldKind::boolean) {
      v = !scenario_value(sc, f.name)->get<bool>();
    } else if (kind == FieldKind::text) {
      v = "renamed";
    } else {
      continue;  // arrays: above
    }
    ScenarioSpec edited = sc;
    set_scenario_value(edited, f.name, v, {"test", f.name});
    EXPECT_EQ(*scenario_value(edited, f.name), v) << f.name;
    EXPECT_NE(scenario_to_json(edited), scenario_to_json(sc)) << f.name << " is not part of the scenario's identity";
    ++checked;
  }
  EXPECT_GT(checked, 80);
}

TEST(Scenario, TheEnvironmentSetsTheLightTheRunSees) {
  ScenarioSpec spec = load_scenario_spec_file(paper("paper-magnetic.json"));
  ASSERT_EQ(compile_scenario(spec).track.light_zones.size(), 1u);
  set_scenario_value(spec, "environment.light_zone_lux", 30000, {"test", ""});
  set_scenario_value(spec, "environment.ambient_lux", 50, {"test", ""});
  set_scenario_value(spec, "environment.strip.width_mm", 25, {"test", ""});
  const Scenario sc = compile_scenario(spec);
  EXPECT_DOUBLE_EQ(sc.track.light_zones[0].lux, 30000);
  EXPECT_DOUBLE_EQ(sc.track.ambient_lux, 50);
  EXPECT_DOUBLE_EQ(sc.strip.width_mm, 25);
  EXPECT_DOUBLE_EQ(sc.spec.declared_track.light_zones[0].lux, 12000) << "the track file's own value is kept";
  set_scenario_value(spec, "environment.light_zones_enabled", false, {"test", ""});
  EXPECT_TRUE(compile_scenario(spec).track.light_zones.empty());
  set_scenario_value(spec, "environment.light_zones_enabled", true, {"test", ""});
  EXPECT_EQ(compile_scenario(spec).track.light_zones.size(), 1u) << "switching the light back on restores the zone";
  // The strip is as wide as the track's line unless the scenario says so; a compiled
  // scenario is its spec (the same identity).
  const ScenarioSpec plain = load_scenario_spec_file(paper("paper-magnetic.json"));
  EXPECT_DOUBLE_EQ(compile_scenario(plain).strip.width_mm, plain.declared_track.line_width_mm);
  EXPECT_EQ(scenario_to_json(compile_scenario(spec).spec), scenario_to_json(spec));
}

}  // namespace
}  // namespace magnav::sim
