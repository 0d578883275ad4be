// What the user hears about a track and a run while the analysis works: one line each,
// for the front end's progress stream (stderr in the CLI, warnings in Python).
#pragma once

#include <string>
#include <vector>

#include "analysis/align.hpp"
#include "core/track.hpp"

namespace magnav {

// The notes loading left on the track, and where its line crosses itself (there the
// nearest point is ambiguous: the alignment goes by the robot's progress along the line).
std::vector<std::string> track_notes(const std::string& source, const Track& track);
// What the run left out, and how it was weighted and projected.
std::vector<std::string> aligned_notes(const std::string& log, const AlignedRun& aligned);

}  // namespace magnav
