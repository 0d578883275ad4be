// Any bytes as a track file: a track (whose queries then work, its segments from the
// curvature tiling it when it declares none) or an InputError.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "core/track_crossings.hpp"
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
    // Segments found from the curvature tile the track in order.
    if (t.regions_from == magnav::RegionSource::curvature) {
      double s = 0.0;
      for (const magnav::TrackRegion& r : t.regions) {
        if (r.kind == magnav::RegionKind::light_zone) continue;
        if (!(std::abs(r.s_start_mm - s) <= 1e-6 * std::max(1.0, t.length_mm)) || !(r.s_end_mm > r.s_start_mm))
          __builtin_trap();
        s = r.s_end_mm;
      }
    }
    (void)magnav::find_track_crossings(t);
    (void)magnav::track_info_json(t).dump();
  } catch (const magnav::InputError&) {
  }
  return 0;
}
