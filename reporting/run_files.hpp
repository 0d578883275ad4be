// The files of an analysis's scoring (deviation.csv is written beside the scoring, by the
// job).
#pragma once

#include <string>
#include <vector>

#include "analysis/metrics.hpp"
#include "analysis/report.hpp"

namespace magnav {

// What each run's folder and the job's folder hold besides deviation.csv: metrics.json
// (naming its inputs[i]), regions.md and regions.csv per run in dirs[i], and
// out/table1.{md,csv,tex}. Each file is written atomically.
void write_run_files(const std::string& out, const std::vector<std::string>& dirs, const std::vector<RunMetrics>& runs,
                     const std::vector<RunInputs>& inputs, const ResultsTable& table);

}  // namespace magnav
