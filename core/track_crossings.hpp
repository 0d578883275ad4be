// Where a track's line crosses itself (a figure-eight, a course drawn over itself): there
// two legs of the line are equally near, and only the robot's progress along the line says
// which one it is on. The alignment follows that progress; this says where it must.
#pragma once

#include <vector>

#include "core/track.hpp"

namespace magnav {

struct TrackCrossing {
  Vec2 at;             // where the line crosses
  double s_first_mm;   // its arc length on the first leg through the point ...
  double s_second_mm;  // ... and on the second
};

// The main line's crossings, in order of s_first_mm (its branches are not searched: a
// fork and a merge meet the line by design). The line is followed in steps of at most
// 5 mm; legs that meet within 10 mm of arc length (a vertex, the start of a loop) are one
// leg, not a crossing.
std::vector<TrackCrossing> find_track_crossings(const Track& track);

}  // namespace magnav
