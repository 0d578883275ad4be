// The content of the paper's figures: what each shows, computed from the model's own code
// and runs, drawn with the renderer's plots. Every number a figure prints comes from the
// track file, the scenario or the run's metrics.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "analysis/report.hpp"
#include "core/track.hpp"
#include "paper/paper_run.hpp"
#include "experiments/validation.hpp"
#include "render/canvas.hpp"
#include "sim/scheduler.hpp"

namespace magnav::paper {

// Fig. 5: the five Hall voltages and E_pos against the strip's lateral offset, from the
// strip-field model and the firmware's estimator, raw formula and calibrated.
struct Fig5Data {
  std::vector<double> offset_mm;
  std::vector<std::vector<double>> volts;        // per channel, per offset
  std::vector<double> channel_positions_mm;
  std::vector<double> estimate_raw_mm, estimate_calibrated_mm;  // NAN where the line is not seen
};
Fig5Data fig5_data(const sim::Scenario& magnetic);
void draw_fig5_hall_array(render::Canvas& c, const Fig5Data& d);

// Fig. 6: the benchmark track with its pieces, lengths and light zones, to scale.
void draw_fig6_track(render::Canvas& c, const Track& track);

// Fig. 7: the sensors' mounting and clearances, to scale, from the two scenarios: (a) the IR
// modules over flush tape, (b) the Hall array over the strip, whose thickness leaves the
// air gap the field model uses (mount height less the strip's thickness).
struct Fig7Data {
  double ir_clearance_mm = 0, tape_width_mm = 0;
  double hall_clearance_mm = 0, strip_thickness_mm = 0, strip_width_mm = 0;
  double air_gap_mm() const { return hall_clearance_mm - strip_thickness_mm; }
};
Fig7Data fig7_data(const sim::Scenario& ir, const sim::Scenario& magnetic);
void draw_fig7_mounting(render::Canvas& c, const Fig7Data& d);

// Fig. 8: the task timeline on two cores and on one, from simulator traces.
struct TimelineRates {
  double balance_hz = 200, navigation_hz = 50;
};
void draw_fig8_timeline(render::Canvas& c, const sim::Trace& dual, const sim::Trace& single, const TimelineRates& rates);

// Figs. 9 and 10: a filmstrip of the run above its error against distance.
using Filmstrip = std::vector<std::pair<cv::Mat, std::string>>;
void draw_run_figure(render::Canvas& c, const PaperRun& run, const Filmstrip& frames, bool ir, double y_limit_mm);

// Both runs' leading-sensor paths over the track.
void draw_trajectories(render::Canvas& c, const Track& track, const std::vector<const PaperRun*>& runs,
                       const std::vector<std::string>& names);

// Table I as a figure.
void draw_table(render::Canvas& c, const ResultsTable& table);

// The validation: each cell's band against the paper's value; which parameter moves which cell.
void draw_validation_bands(render::Canvas& c, const experiments::ValidationResult& r);
void draw_validation_sensitivity(render::Canvas& c, const experiments::ValidationSpec& spec,
                                 const experiments::ValidationResult& r);

}  // namespace magnav::paper
