// deviation.csv: the signed lateral error of every sample on the track, with its lap, its
// arc length within the lap, its heading error and the regions it lies in — the data
// behind every figure of a run, for any plotting tool.
#pragma once

#include <string>

#include "analysis/align.hpp"
#include "core/track.hpp"

namespace magnav {

// Columns: t_s, lap, s_mm, e_mm, heading_err_rad (empty without a heading), region (the
// names of the regions holding the sample, "; "-separated; empty in none).
std::string deviation_csv(const AlignedRun& run, const Track& track);
// The same written to `path` atomically, in pieces of about a megabyte: a million-row log's
// 70 MB never held whole in memory.
void write_deviation_csv(const std::string& path, const AlignedRun& run, const Track& track);

}  // namespace magnav
