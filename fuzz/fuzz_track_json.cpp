// Any bytes as a track file: a track (whose queries then work) or an InputError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "core/track_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    magnav::Track t = magnav::track_from_json(magnav::parse_json_text(text, "fuzz.json"), "fuzz.json");
    for (double f : {0.0, 0.3, 0.7, 1.0}) {
      const magnav::Pose2 p = magnav::track_pose_at(t, f * t.length_mm);
      const magnav::TrackProjection pr = magnav::project_to_track(t, p.position + magnav::Vec2{1.0, -2.0});
      if (!std::isfinite(pr.s_mm) || !std::isfinite(pr.lateral_mm)) __builtin_trap();
    }
    (void)magnav::track_info_json(t).dump();
  } catch (const magnav::InputError&) {
  }
  return 0;
}
