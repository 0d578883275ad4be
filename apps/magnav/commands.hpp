// Each sub-command registers its options on the CLI and, when chosen, sets the action
// that main() runs after parsing: one call into the library per verb. Actions return the
// process exit code.
#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/option_names.hpp"
#include "reporting/analyze_job.hpp"
#include "reporting/report_job.hpp"
#include "views/figure_request.hpp"

namespace magnav::cli {

using Action = std::function<int()>;

// Progress and notes go to stderr, one line each, the options they name spelled as flags;
// results to stdout.
inline void log_to_stderr(const std::string& line) {
  std::fprintf(stderr, "%s\n", spell_options(line, OptionSpelling::cli).c_str());
}

// What draws analyze's --figures and --figure (magnav-render's; null in the render-free
// magnav, which forwards such a command before parsing it).
using AnalyzeWithFigures = std::function<AnalyzeResult(const AnalyzeJob&, const views::FigureRequest&,
                                                       const std::function<void(const std::string&)>&)>;

// What draws the figures a report's run folder lacks (magnav-render's; null in magnav).
using ReportFigureDrawer = std::function<std::vector<ReportFigure>(const ReportRun&)>;

void add_track_command(CLI::App& app, Action& action);
void add_log_command(CLI::App& app, Action& action);
void add_options_command(CLI::App& app, Action& action);
void add_analyze_commands(CLI::App& app, Action& action, AnalyzeWithFigures figures);
// `draw_figures`: how a run whose folder lacks its figures gets them (magnav-render's;
// none in the render-free magnav, which hands such a report to magnav-render).
void add_report_command(CLI::App& app, Action& action, ReportFigureDrawer draw_figures);
void add_simulate_command(CLI::App& app, Action& action);
void add_sweep_command(CLI::App& app, Action& action);
void add_figures_commands(CLI::App& app, Action& action);
void add_studies_command(CLI::App& app, Action& action);
void add_validate_command(CLI::App& app, Action& action);
void add_tune_command(CLI::App& app, Action& action);

}  // namespace magnav::cli
