// The declared table of a scenario's fields: dotted path from the scenario's root, unit,
// type and valid range, and where the value lives in the ScenarioSpec struct. Like the
// firmware's parameter table (firmware/params.cpp), which the "robot.firmware" group
// delegates to.
#pragma once

#include <cstddef>
#include <span>

#include "core/json_reader.hpp"
#include "sim/scenario.hpp"

namespace magnav::sim {

enum class FieldType { real, integer, boolean, real_array, text, seed };

struct ScenarioField {
  const char* path;
  const char* unit;
  FieldType type;
  Bounds bounds;                       // real, integer (both ends given), real_array elements
  void* (*at)(ScenarioSpec&);          // the field; its C++ type follows `type`
  int (*length)(const ScenarioSpec&);  // real_array: how many values it takes
};

std::span<const ScenarioField> scenario_fields();

// The group whose keys the firmware's own table checks.
inline constexpr std::string_view kFirmwareGroup = "robot.firmware";

}  // namespace magnav::sim
