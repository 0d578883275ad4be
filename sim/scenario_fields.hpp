// The declared table of a scenario's fields (core/declared_field.hpp): dotted path from
// the scenario's root, unit, valid range, and where the value lives in the ScenarioSpec.
// Like the firmware's parameter table (firmware/params.cpp), which the "robot.firmware"
// group delegates to.
#pragma once

#include <span>
#include <string_view>

#include "core/declared_field.hpp"
#include "sim/scenario.hpp"

namespace magnav::sim {

using ScenarioField = DeclaredField<ScenarioSpec>;

std::span<const ScenarioField> scenario_fields();

// The group whose keys the firmware's own table checks.
inline constexpr std::string_view kFirmwareGroup = "robot.firmware";

}  // namespace magnav::sim
