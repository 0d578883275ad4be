// The analysis as the tests call it most: analyze_run on a table or a file, in one line.
#pragma once

#include <string>

#include "analysis/analyze.hpp"

namespace magnav::test {

// A table of the test's own (columns in the CSV's names), scored: its metrics.
inline RunMetrics analyze_table(const TelemetryTable& log, const Track& track, const AnalysisOptions& options,
                                const std::string& source) {
  return analyze_run(AnalysisInput::of_table(log, source), track, options).metrics;
}

// A log file, read, aligned and scored as `magnav analyze` does it.
inline AnalysedRun analyze_file(const std::string& path, const Track& track, const AnalysisOptions& options) {
  return analyze_run(AnalysisInput::file(path), track, options);
}

}  // namespace magnav::test
