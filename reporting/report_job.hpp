// `magnav report`: the folders analyze (or simulate) wrote -> one self-contained HTML page.
// Reads metrics.json, the SVG figures beside it and, for several logs analysed together,
// the comparison figures; it draws nothing itself, so it needs no renderer. A run whose
// folder lacks its figures has them drawn by the caller's `draw_figures` where it gives one
// (magnav-render does: views/report_figures.hpp), from the run's log analysed anew.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "reporting/html_report.hpp"

namespace magnav {

struct ReportJob {
  // Each: a run's folder (it holds metrics.json), or the folder analyze wrote for several
  // logs (its run folders, in its Table I's order, and its comparison figures).
  std::vector<std::string> dirs;
  std::vector<std::string> names;  // one per run, or none (each metrics.json's name)
  std::string out;                 // the page
  std::string title = "MagNav run report";
  std::string limits, baseline;  // checks shown for every run ("" : none)
  double max_regression_pct = 5.0;
  std::vector<std::string> videos;  // linked relative to the page, or embedded
  bool embed_videos = false;
  // A run's figures its folder lacks, drawn (in the order of run_figure_files, those it can
  // draw; the rest keep their note), or none given: the notes say how to draw them.
  std::function<std::vector<ReportFigure>(const ReportRun& run)> draw_figures;
};

// Where a run folder's log is: its metrics.json's inputs.telemetry, relative to the folder
// where it lies there, else as written (relative to the working folder); "" when it is in
// neither place.
std::string run_log_path(const ReportRun& run);
// The same for its track file (inputs.track).
std::string run_track_path(const ReportRun& run);

// Every file read and checked before anything is written. Throws InputError naming the
// folder or file it cannot use.
Report load_report(const ReportJob& job);
// load_report, then the page written atomically to job.out; returns the report.
Report run_report_job(const ReportJob& job, const std::function<void(const std::string&)>& log);

// The figures a folder of one run may hold, in the order a report shows them.
struct RunFigureFile {
  const char* id;  // file stem: error-vs-distance.svg
  const char* title;
};
const std::vector<RunFigureFile>& run_figure_files();

}  // namespace magnav
