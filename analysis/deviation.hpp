// deviation.csv: the signed lateral error of every sample on the track, with its lap, its
// arc length within the lap, its heading error and the regions it lies in — the data
// behind every figure of a run, for any plotting tool.
#pragma once

#include <string>
#include <vector>

#include "analysis/align.hpp"
#include "core/track.hpp"

namespace magnav {

// Columns: t_s, lap, s_mm, e_mm, heading_err_rad (empty without a heading), region (the
// names of the regions holding the sample, "; "-separated; empty in none). t_s is the log's
// own time, read back exactly (empty for a log without a clock); s_mm and e_mm are rounded to 0.1 um and
// heading_err_rad to 1 urad: far below any line sensor's resolution, and the rounding spares the shortest round-trip
// search for every computed value (15 % of a big log's analysis before).
std::string deviation_csv(const AlignedRun& run, const Track& track);
// The same written to `path` atomically: a long log's first half in pieces of about a
// megabyte while its second half is formatted on another thread.
// A long log's rows formatted on a second core where `parallelism` allows.
void write_deviation_csv(const std::string& path, const AlignedRun& run, const Track& track,
                         const Parallelism& parallelism = {});

// The same rows as columns (a Python caller's arrays): region as a code into `regions`,
// the distinct cells of the CSV's region column ("" first: in no region).
struct DeviationColumns {
  Column<double> t_s, s_mm, e_mm, heading_err_rad;  // heading_err_rad: NaN without a heading
  Column<int> lap, region;
  std::vector<std::string> regions;
};
DeviationColumns deviation_columns(const AlignedRun& run, const Track& track);

}  // namespace magnav
