// `magnav report`: the folders analyze (or simulate) wrote -> one self-contained HTML page.
// Reads only files: metrics.json, the SVG figures beside it and, for several logs analysed
// together, the comparison figures; it draws nothing itself, so it needs no renderer.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/html_report.hpp"

namespace magnav {

struct ReportJob {
  // Each: a run's folder (it holds metrics.json), or the folder analyze wrote for several
  // logs (its run folders, in its Table I's order, and its comparison figures).
  std::vector<std::string> dirs;
  std::vector<std::string> names;  // one per run, or none (each metrics.json's name)
  std::string out;                 // the page
  std::string title = "MagNav run report";
  std::string limits, baseline;    // checks shown for every run ("" : none)
  double max_regression_pct = 5.0;
  std::vector<std::string> videos;  // linked relative to the page, or embedded
  bool embed_videos = false;
};

// Every file read and checked before anything is written. Throws InputError naming the
// folder or file it cannot use.
Report load_report(const ReportJob& job);
// load_report, then the page written atomically to job.out; returns the report.
Report run_report_job(const ReportJob& job, const std::function<void(const std::string&)>& log);

// The figures a folder of one run may hold, in the order a report shows them.
struct RunFigureFile {
  const char* id;     // file stem: error-vs-distance.svg
  const char* title;
};
const std::vector<RunFigureFile>& run_figure_files();

}  // namespace magnav
