// magnav figures: the main job. Simulates the paper's two runs and writes every figure
// software can make of the paper (PNG and SVG), Table I, the runs and their videos.
// magnav video RUN_DIR --out FILE.mp4: a video of one run written by simulate or figures.
#include <cstdio>
#include <memory>
#include <string>

#include "analysis/analyze.hpp"
#include "apps/magnav/commands.hpp"
#include "apps/magnav/run_scoring.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "render/figures.hpp"
#include "render/video.hpp"
#include "sim/trace_json.hpp"

namespace magnav::cli {

namespace {

render::RunData run_data(const sim::Scenario& sc, sim::RunResult run) {
  render::RunData d;
  d.scenario = sc;
  d.run = std::move(run);
  AnalysisOptions opt;
  d.aligned = align_telemetry(d.run.telemetry, sc.track, opt.align, sc.name);
  d.metrics = compute_run_metrics(d.aligned, sc.track, opt.metrics);
  return d;
}

std::pair<int, int> parse_size(const std::string& s) {
  const auto x = s.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument(s);
    const int w = std::stoi(s.substr(0, x)), h = std::stoi(s.substr(x + 1));
    if (w < 64 || h < 64 || w > 4096 || h > 4096 || w % 2 || h % 2) throw std::out_of_range(s);
    return {w, h};
  } catch (const std::exception&) {
    throw InputError("--size: expected WIDTHxHEIGHT, even, 64..4096 (got \"" + s + "\")");
  }
}

void progress_line(const char* what, int done, int total) {
  if (done == total || done % std::max(1, total / 10) == 0) std::fprintf(stderr, "%s: %d/%d frames\n", what, done, total);
}

struct FiguresArgs {
  std::string scenarios = "scenarios";
  std::string out = "out";
  bool videos = true;
  std::string size = "960x540";
  double fps = 25;
};

int run_figures(const FiguresArgs& a) {
  const std::string sdir = a.scenarios;
  sim::Scenario mag_sc = sim::load_scenario_file(sdir + "/paper-magnetic.json");
  sim::Scenario ir_sc = sim::load_scenario_file(sdir + "/paper-ir.json");
  const auto [vw, vh] = parse_size(a.size);
  // Everything that can fail for want of a font or OpenGL fails before any file is written.
  auto font = render::Font::load_default();
  auto gl = render::OffscreenGl::create(800, 600);
  std::fprintf(stderr, "figures: OpenGL %s via %s\n", gl->version().c_str(), gl->provider().c_str());
  std::fprintf(stderr, "figures: simulating %s and %s\n", mag_sc.name.c_str(), ir_sc.name.c_str());
  render::RunData mag = run_data(mag_sc, sim::run_scenario(mag_sc));
  render::RunData ir = run_data(ir_sc, sim::run_scenario(ir_sc));
  nlohmann::json single_doc = sim::resolve_scenario_file(sdir + "/paper-magnetic.json");
  single_doc["robot"]["scheduler"]["dual_core"] = false;
  const sim::Scenario single_sc = sim::scenario_from_resolved(single_doc, sdir + "/paper-magnetic.json");
  const sim::RunResult single = sim::run_scenario(single_sc);

  for (const render::RunData* r : {&ir, &mag}) {
    write_run_folder(a.out + "/runs/" + r->scenario.name, r->run, r->scenario);
  }
  const std::vector<std::string> names = {"IR Optical (Control)", "Magnetic (Proposed)"};
  ResultsTable table = build_results_table({ir.metrics, mag.metrics}, names, mag_sc.track);
  write_file_atomically(a.out + "/table1/table1.md", table_to_markdown(table));
  write_file_atomically(a.out + "/table1/table1.csv", table_to_csv(table));
  write_file_atomically(a.out + "/table1/table1.tex", table_to_latex(table));

  std::fprintf(stderr, "figures: rendering\n");
  const std::string fig = a.out + "/figures";
  render::write_figure(fig, "fig5", 1050, 1300, font, [&](render::Canvas& c) { render::draw_fig5_hall_array(c, mag_sc); });
  render::write_figure(fig, "fig6", 1050, 900, font, [&](render::Canvas& c) { render::draw_fig6_track(c, mag_sc.track); });
  render::write_figure(fig, "fig8", 2150, 1000, font, [&](render::Canvas& c) {
    render::draw_fig8_timeline(c, mag.run.trace, single.trace, 0);
  });
  const double ylim = 30.0;  // the same Y scale for Fig. 9 and Fig. 10
  const auto ir_frames = render::filmstrip(*gl, ir, {250, 430, 700, 800, std::min(900.0, ir.metrics.max_s_mm + 60)}, false, 420);
  render::write_figure(fig, "fig9", 2150, 1400, font, [&](render::Canvas& c) { render::draw_run_figure(c, ir, ir_frames, true, ylim); });
  const auto mag_frames = render::filmstrip(*gl, mag, {430, 976, 1100, 1900, 2600}, true, 420);
  render::write_figure(fig, "fig10", 2150, 1400, font, [&](render::Canvas& c) { render::draw_run_figure(c, mag, mag_frames, false, ylim); });
  render::write_figure(fig, "trajectories", 1050, 1000, font, [&](render::Canvas& c) {
    render::draw_trajectories(c, mag_sc.track, {&ir, &mag}, {"IR", "magnetic"});
  });
  render::write_figure(fig, "table1", 2150, 860, font, [&](render::Canvas& c) { render::draw_table(c, table); });
  std::fprintf(stderr, "figures: wrote %s\n", fig.c_str());

  if (a.videos) {
    auto vgl = render::OffscreenGl::create(vw, vh);
    for (const render::RunData* r : {&ir, &mag}) {
      render::VideoOptions vo;
      vo.width = vw, vo.height = vh, vo.fps = a.fps;
      const std::string what = "video " + r->scenario.name;
      auto res = render::write_run_video(*vgl, *r, a.out + "/videos/" + r->scenario.name + ".mp4", vo,
                                         [&](int d, int t) { progress_line(what.c_str(), d, t); });
      std::fprintf(stderr, "figures: %s, %d frames, %s\n", res.path.c_str(), res.frames, res.codec.c_str());
    }
  }
  std::printf("%s", table_to_markdown(table).c_str());
  return 0;
}

struct VideoArgs {
  std::string run_dir;
  std::string out;
  std::string size = "1280x720";
  double fps = 30;
  std::string view = "chase";
  double max_seconds = 0;
  int msaa = 4;
};

int run_video(const VideoArgs& a) {
  const auto [w, h] = parse_size(a.size);
  nlohmann::json metrics = parse_json_file(a.run_dir + "/metrics.json");
  if (!metrics.contains("simulation") || !metrics["simulation"].contains("scenario")) {
    throw InputError(a.run_dir + "/metrics.json: /simulation/scenario: missing (a video needs a simulated run)");
  }
  nlohmann::json doc = sim::resolve_scenario_file(metrics["simulation"]["scenario"].get<std::string>());
  doc["seed"] = metrics["simulation"]["seed"];
  sim::Scenario sc = sim::scenario_from_resolved(doc, metrics["simulation"]["scenario"].get<std::string>());
  sim::RunResult run;
  run.telemetry = read_telemetry_csv(a.run_dir + "/telemetry.csv");
  render::RunData data = run_data(sc, std::move(run));
  auto gl = render::OffscreenGl::create(w, h, a.msaa);
  render::VideoOptions vo;
  vo.width = w, vo.height = h, vo.fps = a.fps, vo.chase = a.view == "chase", vo.max_seconds = a.max_seconds;
  auto res = render::write_run_video(*gl, data, a.out, vo, [](int d, int t) { progress_line("video", d, t); });
  std::printf("%s: %d frames of %dx%d at %.0f fps, %s\n", res.path.c_str(), res.frames, w, h, a.fps, res.codec.c_str());
  return 0;
}

}  // namespace

void add_figures_commands(CLI::App& app, Action& action) {
  auto f = std::make_shared<FiguresArgs>();
  CLI::App* c = app.add_subcommand("figures", "Simulate the paper's runs; write its figures, Table I and videos");
  c->add_option("--scenarios", f->scenarios, "folder with paper-magnetic.json and paper-ir.json")->capture_default_str();
  c->add_option("--out", f->out, "output folder")->capture_default_str();
  c->add_flag("!--no-videos", f->videos, "skip the videos");
  c->add_option("--video-size", f->size, "video frame size, WIDTHxHEIGHT")->capture_default_str();
  c->add_option("--fps", f->fps, "video frame rate")->check(CLI::Range(1.0, 120.0))->capture_default_str();
  c->callback([&action, f] { action = [f] { return run_figures(*f); }; });

  auto v = std::make_shared<VideoArgs>();
  CLI::App* vc = app.add_subcommand("video", "Render a simulated run (a folder from simulate) to a video");
  vc->add_option("RUN_DIR", v->run_dir, "folder with telemetry.csv and metrics.json")->required();
  vc->add_option("--out", v->out, "video file (.mp4; .avi if only MJPG is available)")->required();
  vc->add_option("--size", v->size, "WIDTHxHEIGHT")->capture_default_str();
  vc->add_option("--fps", v->fps, "frames per second")->check(CLI::Range(1.0, 120.0))->capture_default_str();
  vc->add_option("--view", v->view, "chase or top")->check(CLI::IsMember({"chase", "top"}))->capture_default_str();
  vc->add_option("--max-seconds", v->max_seconds, "stop after this much run time (0: whole run)")->check(CLI::NonNegativeNumber);
  vc->add_option("--msaa", v->msaa, "anti-aliasing samples per pixel; 1 renders ~3x faster on llvmpipe, with jagged edges")
      ->check(CLI::IsMember({1, 2, 4, 8}))
      ->capture_default_str();
  vc->callback([&action, v] { action = [v] { return run_video(*v); }; });
}

}  // namespace magnav::cli
