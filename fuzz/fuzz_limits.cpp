// Any bytes as a limits file, checked against a fixed metrics document.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "analysis/check_report.hpp"
#include "analysis/limits.hpp"
#include "core/error.hpp"
#include "core/json_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const nlohmann::json metrics = nlohmann::json::parse(
      R"({"status": "completed", "overall": {"rmse_mm": 2.1, "iae_mm_s": null}, "segments": [{"max_abs_mm": 0.5}],
          "a/b": {"~x": 1}})");
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    auto limits = magnav::limits_from_json(magnav::parse_json_text(text, "limits.json"), "limits.json");
    (void)magnav::check_limits(metrics, limits, "limits.json");
  } catch (const magnav::InputError&) {
  }
  return 0;
}
