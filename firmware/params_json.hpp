// Host side: firmware parameters from JSON (the "firmware" object of a robot file),
// read through the declared parameter table. Missing keys keep their defaults.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "firmware/params.hpp"

namespace magnav::fw {

// Throws magnav::InputError naming `source` and the JSON path of the first problem:
// unknown key, wrong type, value outside the table's range, wrong array length.
FirmwareParams firmware_params_from_json(const nlohmann::json& j, const std::string& source, const std::string& path,
                                         FirmwareParams base = {});

// Sets the parameter at a dotted path of the table ("steering.kp_mm_s_per_mm"), or every
// parameter of a group from an object ("steering": {...}), then checks the whole struct.
// Errors read "SOURCE: JSON_PATH: why", naming where the value came from.
void set_firmware_param(FirmwareParams& p, const std::string& path, const nlohmann::json& value,
                        const std::string& source, const std::string& json_path);

// Every parameter with its value and unit: {"balance.kp_mm_s2_per_deg": {"value": 220, "unit": ...}}.
nlohmann::json firmware_params_to_json(const FirmwareParams& p);

}  // namespace magnav::fw
