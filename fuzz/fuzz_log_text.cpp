// Any bytes as a text log of any format the reader tells apart (a CSV dialect, a TUM
// trajectory): a table or an InputError, never a crash; and a dialect read back from the
// plain CSV it was rewritten to gives the same table.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "core/log_read.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    if (magnav::detect_log_format("fuzz.txt", text) == magnav::LogFormat::tum) {
      const magnav::TelemetryTable t = magnav::parse_tum_trajectory(text, "fuzz.tum");
      if (t.rows() == 0 || t.names.size() != 4) __builtin_trap();
    } else {
      const magnav::TelemetryTable t = magnav::parse_telemetry_csv(text, "fuzz.csv");
      const magnav::TelemetryTable back = magnav::parse_telemetry_csv(magnav::format_telemetry_csv(t), "again.csv");
      if (back.rows() != t.rows() || back.names != t.names) __builtin_trap();
    }
  } catch (const magnav::InputError&) {
  }
  return 0;
}
