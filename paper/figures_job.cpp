#include <algorithm>
#include <filesystem>
#include <memory>

#include "analysis/report.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "paper/jobs.hpp"
#include "paper/paper_figures.hpp"
#include "paper/table_columns.hpp"
#include "render/figure_file.hpp"
#include "render/filmstrip.hpp"
#include "render/offscreen_gl.hpp"
#include "render/video.hpp"
#include "sim/simulator.hpp"
#include "views/run_figures.hpp"

namespace magnav::paper {

namespace {

// Which model the table comes from: how the magnetic strip is laid at the vertices (the
// variant magnav validate's declared rule picks; out/validation/hypotheses.md).
std::string model_note(const sim::Scenario& magnetic) {
  const sim::StripParams& strip = magnetic.strip;
  std::string how =
      strip.corner_radius_mm > 0 ? format("bent edgewise round each vertex on a %.0f mm radius", strip.corner_radius_mm)
      : strip.joint_gap_mm > 0   ? format("cut and butted at each vertex with a %.1f mm gap", strip.joint_gap_mm)
                                 : std::string("cut and butted at each vertex");
  return "\nModel: the magnetic strip " + how +
         " (the default of the model variants in out/validation/hypotheses.md); " +
         "the magnetic column is the robot's own estimate, the IR column the physical error.\n";
}

// Where the filmstrips of Figs. 9 and 10 are taken (arc length of the leading sensor, mm):
// the straight before the first corner, its overshoot, the approach to the spotlight and
// the loss (IR); the first corner, the lit vertex, after it, the curve (magnetic). A frame
// is taken at most 60 mm past the farthest point the run reached.
const std::vector<double> kIrFilmstripS = {250, 430, 700, 800, 900};
const std::vector<double> kMagneticFilmstripS = {430, 976, 1100, 1900, 2600};
constexpr double kFilmstripPastEndMm = 60;
constexpr double kErrorAxisMm = 30.0;  // the same Y scale for Fig. 9 and Fig. 10

PaperRun simulate(const sim::Scenario& sc) {
  PaperRun r;
  r.scenario = sc;
  r.run = sim::run_scenario(sc);
  return r;
}

std::vector<double> filmstrip_s(const std::vector<double>& wanted, const RunMetrics& m) {
  std::vector<double> s;
  for (double x : wanted) s.push_back(std::min(x, m.max_s_mm + kFilmstripPastEndMm));
  return s;
}

}  // namespace

namespace {

// The two paper runs (and the magnetic run on one core, for Fig. 8), each run folder
// written with its one analysis.
struct PaperRuns {
  sim::Scenario ir_sc, mag_sc;
  PaperRun ir, mag;
  sim::RunResult single_core;
};
PaperRuns simulate_paper_runs(const FiguresJob& job, const Log& log) {
  PaperRuns p;
  p.ir_sc = sim::load_scenario_file(job.scenarios + "/" + kTableColumns[0].scenario);
  p.mag_sc = sim::load_scenario_file(job.scenarios + "/" + kTableColumns[1].scenario);
  log("figures: simulating " + p.mag_sc.spec.name + " and " + p.ir_sc.spec.name);
  p.mag = simulate(p.mag_sc);
  p.ir = simulate(p.ir_sc);
  sim::ScenarioSpec single_sc = p.mag_sc.spec;
  sim::set_scenario_value(single_sc, "robot.scheduler.dual_core", false, {"figures", "robot.scheduler.dual_core"});
  p.single_core = sim::run_scenario(sim::compile_scenario(single_sc));
  for (PaperRun* r : {&p.ir, &p.mag}) {
    r->scored =
        experiments::write_run_folder(job.out + "/runs/" + r->scenario.spec.name, r->run, r->scenario, &r->aligned);
  }
  return p;
}

// Table I from the runs, each column on its declared channel: Markdown (with the model's
// note), CSV and LaTeX.
ResultsTable write_table1(const FiguresJob& job, const PaperRuns& p) {
  std::vector<RunMetrics> columns;
  std::vector<std::string> names;
  for (const PaperRun* r : {&p.ir, &p.mag}) {
    const TableColumn& col = kTableColumns[columns.size()];
    const auto m = metrics_on_channel(r->scored.metrics, col.channel);
    if (!m)
      throw InputError(r->scenario.spec.name + ": the run has no " + channel_name(col.channel) +
                       " error channel for Table I");
    columns.push_back(*m);
    names.push_back(col.name);
  }
  const ResultsTable table = build_results_table(columns, names, p.mag_sc.track);
  write_file_atomically(job.out + "/table1/table1.md", table_to_markdown(table) + model_note(p.mag_sc));
  write_file_atomically(job.out + "/table1/table1.csv", table_to_csv(table));
  write_file_atomically(job.out + "/table1/table1.tex", table_to_latex(table));
  return table;
}

// The paper's ten figures, the trajectories and Table I drawn, into `fig`.
void write_paper_figures(const std::string& fig, const std::shared_ptr<render::Font>& font, render::OffscreenGl& gl,
                         const PaperRuns& p, const ResultsTable& table, const Log& log) {
  const sim::Scenario &ir_sc = p.ir_sc, &mag_sc = p.mag_sc;
  const PaperRun &ir = p.ir, &mag = p.mag;
  const Fig1Data fig1 = fig1_data(ir_sc, mag_sc);
  render::write_figure(
      fig, "fig1", 2150, 1100, font, [&](render::Canvas& c) { draw_fig1_modalities(c, fig1); }, log);
  const render::RobotLook look = robot_look_of(mag_sc);
  {
    auto fig2_gl = render::OffscreenGl::create(1200, 900);
    const Fig2View fig2 = render_fig2_view(*fig2_gl, look, mag_sc.track);
    render::write_figure(
        fig, "fig2", 2150, 1000, font, [&](render::Canvas& c) { draw_fig2_platform(c, look, fig2); }, log);
  }
  const Fig3Data fig3 = fig3_data(mag_sc);
  render::write_figure(
      fig, "fig3", 2150, 1000, font, [&](render::Canvas& c) { draw_fig3_pendulum(c, fig3); }, log);
  render::write_figure(
      fig, "fig4", 2150, 1150, font, [&](render::Canvas& c) { draw_fig4_architecture(c, mag_sc.spec.robot.firmware); },
      log);
  const Fig5Data fig5 = fig5_data(mag_sc);
  render::write_figure(
      fig, "fig5", 1050, 1300, font, [&](render::Canvas& c) { draw_fig5_hall_array(c, fig5); }, log);
  render::write_figure(
      fig, "fig6", 1050, 900, font, [&](render::Canvas& c) { draw_fig6_track(c, mag_sc.track); }, log);
  const Fig7Data fig7 = fig7_data(ir_sc, mag_sc);
  render::write_figure(
      fig, "fig7", 2150, 640, font, [&](render::Canvas& c) { draw_fig7_mounting(c, fig7); }, log);
  const TimelineRates rates{mag_sc.spec.robot.firmware.balance.rate_hz, mag_sc.spec.robot.firmware.steering.rate_hz};
  render::write_figure(
      fig, "fig8", 2150, 1000, font,
      [&](render::Canvas& c) { draw_fig8_timeline(c, mag.run.trace, p.single_core.trace, rates); }, log);
  const Filmstrip ir_frames = render::render_filmstrip(gl, playback_of(ir.scenario, ir.run.telemetry, ir.aligned),
                                                       filmstrip_s(kIrFilmstripS, ir.scored.metrics), 420);
  render::write_figure(
      fig, "fig9", 2150, 1400, font, [&](render::Canvas& c) { draw_run_figure(c, ir, ir_frames, true, kErrorAxisMm); },
      log);
  const Filmstrip mag_frames = render::render_filmstrip(gl, playback_of(mag.scenario, mag.run.telemetry, mag.aligned),
                                                        filmstrip_s(kMagneticFilmstripS, mag.scored.metrics), 420);
  render::write_figure(
      fig, "fig10", 2150, 1400, font,
      [&](render::Canvas& c) { draw_run_figure(c, mag, mag_frames, false, kErrorAxisMm); }, log);
  render::write_figure(
      fig, "trajectories", 1050, 1000, font,
      [&](render::Canvas& c) {
        draw_trajectories(c, mag_sc.track, {&ir, &mag}, {"IR", "magnetic"});
      },
      log);
  render::write_figure(
      fig, "table1", 2150, table_height_px(2150, table), font, [&](render::Canvas& c) { draw_table(c, table); }, log);
}

// Beyond the paper: a robot routed through the junction track by its tags, the route it
// took drawn over every strip of the floor, its forks, merges and branches named.
void write_junction_figure(const FiguresJob& job, const std::string& fig, const std::shared_ptr<render::Font>& font,
                           const Log& log) {
  const std::string file = job.scenarios + "/junction-route.json";
  if (!std::filesystem::exists(file)) return;
  const sim::Scenario jsc = sim::load_scenario_file(file);
  log("figures: simulating " + jsc.spec.name);
  PaperRun j = simulate(jsc);
  j.scored = experiments::write_run_folder(job.out + "/runs/" + jsc.spec.name, j.run, jsc, &j.aligned);
  const std::vector<views::RunSeries> route = {{jsc.spec.name, &j.aligned, &j.scored.metrics}};
  const std::vector<const Track*> floor = views::floor_lines(jsc.layout);
  render::write_figure(
      fig, "junction-route", 1050, views::overlay_height_px(jsc.track, route, floor, 1050), font,
      [&](render::Canvas& c) { views::draw_overlay(c, jsc.track, route, floor); }, log);
}

// Each run's video and the paper's comparison in one (IR and magnetic side by side on one
// clock, each run held on its last frame once it has ended, under how it ended): every
// scene is rendered once, its centre the comparison's panel.
void write_paper_videos(const FiguresJob& job, const PaperRuns& p, const Log& log) {
  render::VideoOptions vo;
  vo.width = job.video_width / 2 * 2, vo.height = job.video_height, vo.fps = job.fps;  // two equal panels
  auto vgl = render::OffscreenGl::create(vo.width, vo.height);
  std::vector<render::RunPlayback> plays;
  std::vector<render::ComparisonPanel> panels;
  std::vector<std::string> paths;
  for (const PaperRun* r : {&p.ir, &p.mag}) {
    plays.push_back(playback_of(r->scenario, r->run.telemetry, r->aligned));
    paths.push_back(job.out + "/videos/" + r->scenario.spec.name + ".mp4");
  }
  for (std::size_t i = 0; i < plays.size(); ++i) {
    const RunMetrics& m = (i == 0 ? p.ir : p.mag).scored.metrics;
    const std::string banner =
        m.status == RunStatus::completed
            ? std::string()
            : format("%s at %.0f mm", m.status == RunStatus::fell ? "fell" : "track lost", m.distance_mm);
    panels.push_back({&plays[i], banner});
  }
  const auto res =
      render::write_run_videos_and_comparison(*vgl, panels, paths, job.out + "/videos/paper-comparison.mp4", vo,
                                              render::video_progress_every_tenth(log, "videos"));
  for (const render::VideoResult& v : res.runs)
    log(format("figures: %s, %d frames, %s", v.path.c_str(), v.frames, v.codec.c_str()));
  log(format("figures: %s, %d frames, %s", res.comparison.path.c_str(), res.comparison.frames,
             res.comparison.codec.c_str()));
}

}  // namespace

// The main job: the paper runs simulated, Table I, every figure, the junction route and
// the videos.
std::string run_figures_job(const FiguresJob& job, const Log& log) {
  auto font = render::Font::load_default();
  auto gl = render::OffscreenGl::create(800, 600);
  log("figures: OpenGL " + gl->version() + " via " + gl->provider());
  const PaperRuns runs = simulate_paper_runs(job, log);
  const ResultsTable table = write_table1(job, runs);
  log("figures: rendering");
  const std::string fig = job.out + "/figures";
  write_paper_figures(fig, font, *gl, runs, table, log);
  write_junction_figure(job, fig, font, log);
  log("figures: wrote " + fig);
  if (job.videos) write_paper_videos(job, runs, log);
  return table_to_markdown(table);
}

}  // namespace magnav::paper
