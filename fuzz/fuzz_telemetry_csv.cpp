// Any bytes as a telemetry log: either a table or an InputError, never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "core/telemetry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (bool keep : {true, false}) {
    try {
      magnav::TelemetryTable t = magnav::parse_telemetry_csv(text, "fuzz.csv", [keep] {
        magnav::TelemetryReadOptions o;
        o.keep_extra_columns = keep;
        return o;
      }());
      // A table that parsed must write back and parse again to the same rows.
      magnav::TelemetryTable back = magnav::parse_telemetry_csv(magnav::format_telemetry_csv(t), "again.csv");
      if (back.rows() != t.rows() || back.names != t.names) __builtin_trap();
    } catch (const magnav::InputError&) {
    }
  }
  return 0;
}
