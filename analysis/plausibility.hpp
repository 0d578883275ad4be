// Whether an aligned run can be this track's: the checks after the alignment pass, each
// refusal saying what to change. Internal to analysis/ (align.cpp's).
#pragma once

#include <string>

#include "analysis/align_pass.hpp"
#include "analysis/aligned_run.hpp"
#include "core/track.hpp"

namespace magnav::align_detail {

// Throws InputError naming `source` when the run cannot be this track's: too few samples
// on it, a pose a median of many line widths off it, a pose in metres, odometry far past
// its end, or a logged error column that is a placeholder.
void refuse_implausible_run(const AlignedRun& run, const Columns& c, const Track& track, RowSpan rows,
                            const std::string& source);

}  // namespace magnav::align_detail
