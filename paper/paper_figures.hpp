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
#include "experiments/validation.hpp"
#include "firmware/params.hpp"
#include "paper/paper_run.hpp"
#include "paper/part_labels.hpp"
#include "render/canvas.hpp"
#include "render/offscreen_gl.hpp"
#include "render/robot_shape.hpp"
#include "sim/scheduler.hpp"

namespace magnav::paper {

// Fig. 1: the two sensing modalities over their lines, from the scenarios: (a) the IR
// modules over the tape, their analog node across it at room light and under the track's
// spotlight against the comparator's threshold; (b) the Hall array over the strip, the
// SS49E output across it (which no light changes). Lateral positions + to the robot's right.
struct Fig1Data {
  double tape_width_mm = 0, strip_width_mm = 0, ambient_lux = 0, spot_lux = 0;
  std::vector<double> ir_right_mm, hall_right_mm;  // sensor positions, sorted
  std::vector<double> lateral_mm;                  // the line's centre at 0
  std::vector<double> ir_node_ambient_v, ir_node_spot_v, hall_v;
  double ir_threshold_v = 0, hall_null_v = 0;
};
Fig1Data fig1_data(const sim::Scenario& ir, const sim::Scenario& magnetic);
void draw_fig1_modalities(render::Canvas& c, const Fig1Data& d);

// Fig. 2: the platform's arrangement: (a) a lit 3-D render of the robot built from the
// scenario (render::robot_shape) with its parts labelled, (b) its bottom view to scale.
struct Fig2View {
  cv::Mat image;                  // the render, BGR
  std::vector<PartLabel> labels;  // anchors in the render's pixels
};
Fig2View render_fig2_view(render::OffscreenGl& gl, const render::RobotLook& look, const Track& track);
void draw_fig2_platform(render::Canvas& c, const render::RobotLook& look, const Fig2View& view);

// Fig. 3: (a) the robot's side view to scale with its wheel radius, COM height, height and
// look-ahead; (b) the free-body diagram of the wheeled inverted pendulum, r and l and the
// masses from the plant the simulator integrates.
struct Fig3Data {
  render::RobotLook look;
  double body_mass_kg = 0, wheel_mass_kg = 0;
};
Fig3Data fig3_data(const sim::Scenario& sc);
void draw_fig3_pendulum(render::Canvas& c, const Fig3Data& d);

// Fig. 4: the cascaded control as a block diagram (perception, control logic, actuation),
// each block's gains and limits and each task's rate read from the firmware's declared
// parameter table for `fw` (the scenario's firmware parameters).
void draw_fig4_architecture(render::Canvas& c, const fw::FirmwareParams& fw);

// Fig. 5: the five Hall voltages and E_pos against the strip's lateral offset, from the
// strip-field model and the firmware's estimator, raw formula and calibrated.
struct Fig5Data {
  std::vector<double> offset_mm;
  std::vector<std::vector<double>> volts;  // per channel, per offset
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
void draw_fig8_timeline(render::Canvas& c, const sim::Trace& dual, const sim::Trace& single,
                        const TimelineRates& rates);

// Figs. 9 and 10: a filmstrip of the run above its error against distance.
using Filmstrip = std::vector<std::pair<cv::Mat, std::string>>;
void draw_run_figure(render::Canvas& c, const PaperRun& run, const Filmstrip& frames, bool ir, double y_limit_mm);

// Both runs' leading-sensor paths over the track.
void draw_trajectories(render::Canvas& c, const Track& track, const std::vector<const PaperRun*>& runs,
                       const std::vector<std::string>& names);

// Table I as a figure.
void draw_table(render::Canvas& c, const ResultsTable& table);
// The height draw_table needs at a width, every row and the rules round them included.
int table_height_px(int width, const ResultsTable& table);

// The validation: each cell's band against the paper's value; which parameter moves which cell.
void draw_validation_bands(render::Canvas& c, const experiments::ValidationResult& r);
void draw_validation_sensitivity(render::Canvas& c, const experiments::ValidationSpec& spec,
                                 const experiments::ValidationResult& r);

}  // namespace magnav::paper
