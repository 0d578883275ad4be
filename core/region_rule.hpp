// Metric regions derived from a track's geometry by one declared rule, so that no window is
// chosen after seeing results (DESIGN.md, "The paper track"): a turn90 window around each
// vertex, a curve window over each arc, a light_zone window over the stretch of line inside
// each light zone's disc, and the straight parts outside all of these and past the start
// transient.
#pragma once

#include <optional>
#include <vector>

#include "core/span.hpp"
#include "core/track.hpp"

namespace magnav {

struct RegionRule {
  double turn_before_mm = 50.0;       // a turn90 window opens this far before the vertex ...
  double turn_after_mm = 150.0;       // ... and closes this far after it
  double start_transient_mm = 100.0;  // the release and the ramp to cruise speed: not a straight
  bool operator==(const RegionRule&) const = default;
};

// The stretch of centreline inside a light zone's disc, first to last point (at 1 mm
// resolution), or nullopt when the line does not pass through it.
std::optional<Span> lit_span_mm(const Track& track, const LightZone& zone);

// Regions named "straight A", "turn 1", "light zone", "curve" (numbered when there are
// several of a kind), in order of s.
std::vector<TrackRegion> regions_by_rule(const Track& track, const RegionRule& rule);

}  // namespace magnav
