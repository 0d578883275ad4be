#include "views/jobs.hpp"

#include <algorithm>
#include <filesystem>

#include "analysis/route_taken.hpp"
#include "core/error.hpp"
#include "core/track_json.hpp"
#include "render/figure_file.hpp"
#include "render/offscreen_gl.hpp"
#include "render/video.hpp"
#include "views/log_playback.hpp"
#include "views/run_figures.hpp"

namespace magnav::views {

namespace {

constexpr const char* kFigureNames[] = {"error-vs-distance", "overlay", "pitch"};

bool wanted(const FigureRequest& f, const std::string& name) {
  return f.all || std::find(f.names.begin(), f.names.end(), name) != f.names.end();
}

// Whether a run can have a figure; why not when it cannot.
std::string cannot_draw(const std::string& figure, const RunSeries& r) {
  if (figure == "overlay" && !has_pose(r)) return "an overlay needs a pose (x_mm, y_mm or sx_mm, sy_mm)";
  if (figure == "pitch" && !has_pitch(r)) return "a pitch figure needs pitch_deg or pitch_true_deg";
  if (figure == "pitch" && r.aligned->weighting != Weighting::time) return "a pitch figure is over time, and this log has no clock (t_s)";
  return "";
}

// `layout`: the track file's, whose lines the overlay shows under a junction run's route.
void draw(const std::string& figure, render::Canvas& c, const Track& track, const std::vector<RunSeries>& runs,
          const Track& layout) {
  if (figure == "error-vs-distance") draw_error_vs_distance(c, track, runs);
  if (figure == "overlay") draw_overlay(c, track, runs, floor_lines(layout));
  if (figure == "pitch") draw_pitch(c, runs);
}

std::pair<int, int> size_of(const std::string& figure) {
  if (figure == "error-vs-distance") return {2150, 900};
  if (figure == "overlay") return {1050, 1000};
  return {1050, 620};
}

}  // namespace

AnalyzeResult run_analyze_with_figures(const AnalyzeJob& job, const FigureRequest& figures, const Log& log) {
  for (const std::string& n : figures.names) {
    if (std::find(std::begin(kFigureNames), std::end(kFigureNames), n) == std::end(kFigureNames)) {
      throw InputError("--figure " + n + ": expected error-vs-distance, overlay or pitch");
    }
  }
  if (figures.any() && job.out.empty()) throw InputError("--figures: give --out DIR for the figure files");
  std::shared_ptr<render::Font> font;
  if (figures.any()) font = render::Font::load_default();
  // Analysed, and the named figures checked against the logs, before any file is written.
  AnalyzeResult written = analyze_logs(job, log);
  std::vector<RunSeries> runs;
  for (std::size_t i = 0; i < written.runs.size(); ++i) runs.push_back({written.names[i], &written.aligned[i], &written.runs[i]});
  for (const std::string& n : figures.names) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (const std::string why = cannot_draw(n, runs[i]); !why.empty()) throw InputError(job.logs[i] + ": " + why);
    }
  }
  if (job.out.empty()) return written;
  write_analysis(job, written);
  for (const char* figure : kFigureNames) {
    if (!wanted(figures, figure)) continue;
    const auto [w, h] = size_of(figure);
    std::vector<RunSeries> drawable;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (const std::string why = cannot_draw(figure, runs[i]); !why.empty()) {
        if (log) log(job.logs[i] + ": no " + figure + " figure: " + why);
        continue;
      }
      render::write_figure(written.dirs[i], figure, w, h, font,
                           [&](render::Canvas& c) { draw(figure, c, written.scored_along[i], {runs[i]}, written.track); }, log);
      drawable.push_back(runs[i]);
    }
    // Runs on a track with junctions are compared where they drove one route.
    const bool one_route = std::all_of(written.scored_along.begin(), written.scored_along.end(),
                                       [&](const Track& t) { return t.name == written.scored_along.front().name; });
    if (drawable.size() > 1 && !one_route) {
      if (log) log(std::string("no comparison-") + figure + " figure: the runs drove different routes");
    } else if (drawable.size() > 1) {
      render::write_figure(job.out, std::string("comparison-") + figure, w, h, font,
                           [&](render::Canvas& c) { draw(figure, c, written.scored_along.front(), drawable, written.track); }, log);
    }
  }
  return written;
}

std::string run_log_video_job(const LogVideoJob& job, const Log& log) {
  if (job.track.empty()) throw InputError("video " + job.log + ": a log needs --track TRACK.json");
  const Track layout = load_track_file(job.track);
  TelemetryReadOptions read;
  read.renames = job.renames;
  const TelemetryTable t = read_telemetry_csv(job.log, read);
  // On a track with junctions the run is measured along the route its pose drove.
  const Track track = layout.branches.empty() ? layout : scoring_route(t, layout, {}, job.log).track;
  const AlignedRun aligned = align_telemetry(t, track, {}, job.log);
  LogLook look;
  look.steps_per_rev = job.steps_per_rev;
  const std::string name = std::filesystem::path(job.log).stem().string();
  render::RunPlayback playback = playback_of_log(t, aligned, track, name, look, job.log);
  if (!layout.branches.empty()) playback.floor = layout;  // every strip on the floor
  auto gl = render::OffscreenGl::create(job.video.width, job.video.height, job.msaa);
  const auto res = render::write_run_video(*gl, playback, job.out, job.video, render::video_progress_every_tenth(log, "video"));
  return render::video_summary(res, job.video);
}

}  // namespace magnav::views
