// Any bytes as the firmware section of a robot file: parameters that validate, or an
// InputError naming the path.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "firmware/params_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    auto p =
        magnav::fw::firmware_params_from_json(magnav::parse_json_text(text, "robot.json"), "robot.json", "/firmware");
    char why[160];
    if (!magnav::fw::validate_params(p, why, sizeof why)) __builtin_trap();
  } catch (const magnav::InputError&) {
  }
  return 0;
}
