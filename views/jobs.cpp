#include "views/jobs.hpp"

#include <algorithm>
#include <filesystem>

#include "analysis/route_taken.hpp"
#include "core/error.hpp"
#include "core/log_read.hpp"
#include "core/track_file.hpp"
#include "render/canvas.hpp"
#include "render/figure_file.hpp"
#include "render/offscreen_gl.hpp"
#include "render/video.hpp"
#include "reporting/report_job.hpp"
#include "views/log_playback.hpp"
#include "views/run_figures.hpp"

namespace magnav::views {

namespace {

// The figures of an analysed run: each one's name, size, what a log needs for it ("" when
// it has that) and what draws it. `layout`: the track file's, whose lines the overlay shows
// under a junction run's route.
struct FigureKind {
  const char* name;
  int width, height;  // height 0: the overlay's, from the path's aspect
  std::string (*cannot_draw)(const RunSeries& r);
  void (*draw)(render::Canvas& c, const Track& track, const std::vector<RunSeries>& runs, const Track& layout);
};

const FigureKind kFigures[] = {
    {"error-vs-distance", 2150, 900, [](const RunSeries&) { return std::string(); },
     [](render::Canvas& c, const Track& track, const std::vector<RunSeries>& runs, const Track&) {
       draw_error_vs_distance(c, track, runs);
     }},
    {"overlay", 1050, 0,
     [](const RunSeries& r) {
       return has_pose(r) ? std::string() : std::string("an overlay needs a pose (x_mm, y_mm or sx_mm, sy_mm)");
     },
     [](render::Canvas& c, const Track& track, const std::vector<RunSeries>& runs, const Track& layout) {
       draw_overlay(c, track, runs, floor_lines(layout));
     }},
    {"pitch", 1050, 620,
     [](const RunSeries& r) {
       if (!has_pitch(r)) return std::string("a pitch figure needs pitch_deg or pitch_true_deg");
       if (r.aligned->weighting != Weighting::time)
         return std::string("a pitch figure is over time, and this log has no clock (t_s)");
       return std::string();
     },
     [](render::Canvas& c, const Track&, const std::vector<RunSeries>& runs, const Track&) { draw_pitch(c, runs); }},
};

const FigureKind* figure_named(const std::string& name) {
  for (const FigureKind& f : kFigures) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

bool wanted(const FigureRequest& f, const std::string& name) {
  return f.all || std::find(f.names.begin(), f.names.end(), name) != f.names.end();
}

}  // namespace

AnalyzeResult run_analyze_with_figures(const AnalyzeJob& job, const FigureRequest& figures, const Log& log) {
  for (const std::string& n : figures.names) {
    if (!figure_named(n)) throw InputError("`figure` " + n + ": expected error-vs-distance, overlay or pitch");
  }
  if (figures.any() && job.out.empty()) throw InputError("`figures`: give `out` DIR for the figure files");
  std::shared_ptr<render::Font> font;
  if (figures.any()) font = render::Font::load_default();
  // The named figures checked against each log once aligned, before any file is written.
  const auto refuse = [&](std::size_t i, const AlignedRun& aligned) {
    for (const std::string& n : figures.names) {
      if (const std::string why = figure_named(n)->cannot_draw({"", &aligned, nullptr}); !why.empty())
        throw InputError(job.logs[i] + ": " + why);
    }
  };
  const AnalyzeResult written = run_analyze_job(job, log, refuse);
  if (job.out.empty()) return written;
  std::vector<RunSeries> runs;
  for (std::size_t i = 0; i < written.runs.size(); ++i)
    runs.push_back({written.names[i], &written.aligned[i], &written.runs[i]});
  for (const FigureKind& kind : kFigures) {
    const std::string figure = kind.name;
    if (!wanted(figures, figure)) continue;
    const int w = kind.width;
    const auto height = [&](const Track& along, const std::vector<RunSeries>& drawn) {
      return kind.height > 0 ? kind.height : overlay_height_px(along, drawn, floor_lines(written.track), w);
    };
    std::vector<RunSeries> drawable;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (const std::string why = kind.cannot_draw(runs[i]); !why.empty()) {
        if (log) log(job.logs[i] + ": no " + figure + " figure: " + why);
        continue;
      }
      render::write_figure(
          written.dirs[i], figure, w, height(written.scored_along[i], {runs[i]}), font,
          [&](render::Canvas& c) { kind.draw(c, written.scored_along[i], {runs[i]}, written.track); }, log);
      drawable.push_back(runs[i]);
    }
    // Runs on a track with junctions are compared where they drove one route.
    const bool one_route = std::all_of(written.scored_along.begin(), written.scored_along.end(),
                                       [&](const Track& t) { return t.name == written.scored_along.front().name; });
    if (drawable.size() > 1 && !one_route) {
      if (log) log(std::string("no comparison-") + figure + " figure: the runs drove different routes");
    } else if (drawable.size() > 1) {
      render::write_figure(
          job.out, std::string("comparison-") + figure, w, height(written.scored_along.front(), drawable), font,
          [&](render::Canvas& c) { kind.draw(c, written.scored_along.front(), drawable, written.track); }, log);
    }
  }
  return written;
}

std::vector<ReportFigure> draw_report_figures(const ReportRun& run) {
  const RunMetrics& m = run.metrics;
  const Track layout = m.regions_from == RegionSource::curvature && m.segment_rule
                           ? load_track_file(run_track_path(run), *m.segment_rule)
                           : load_track_file(run_track_path(run));
  AnalysisOptions options;
  options.align = m.gates.align;
  options.metrics = m.gates.metrics;
  options.align.channel = m.primary.channel == Channel::truth ? ErrorChannel::truth : ErrorChannel::estimated;
  if (m.route) options.route.planned = m.route->planned;
  const AnalysedRun a = analyze_run(AnalysisInput::file(run_log_path(run)), layout, options);
  const std::vector<RunSeries> series = {{run.name, &a.aligned, &a.metrics}};
  const auto font = render::Font::load_default();
  std::vector<ReportFigure> figures;
  for (const RunFigureFile& f : run_figure_files()) {
    const FigureKind* kind = figure_named(f.id);
    if (!kind || !kind->cannot_draw(series.front()).empty()) continue;
    const int h =
        kind->height > 0 ? kind->height : overlay_height_px(a.scored_along, series, floor_lines(layout), kind->width);
    render::SvgCanvas svg(kind->width, h, font);
    kind->draw(svg, a.scored_along, series, layout);
    figures.push_back({f.id, f.title, svg.str()});
  }
  return figures;
}

std::string run_log_video_job(const LogVideoJob& job, const Log& log) {
  if (job.track.empty()) throw InputError("video " + job.log + ": a log needs `track` TRACK.json");
  const Track layout = load_track_file(job.track);
  TelemetryReadOptions read;
  read.renames = job.renames;
  const TelemetryTable t = read_log(job.log, read);  // every column: the playback draws wheels and light
  // Aligned as analyze aligns it (on a track with junctions along the route its pose drove);
  // its columns are renamed already.
  const AnalysedRun run = analyze_run(AnalysisInput::of_table(t, job.log), layout, {}, AnalysisStage::aligned);
  const AlignedRun& aligned = run.aligned;
  const Track& track = run.scored_along;
  LogLook look;
  look.steps_per_rev = job.steps_per_rev;
  const std::string name = std::filesystem::path(job.log).stem().string();
  render::RunPlayback playback = playback_of_log(t, aligned, track, name, look, job.log);
  if (!layout.branches.empty()) playback.floor = layout;  // every strip on the floor
  auto gl = render::OffscreenGl::create(job.video.width, job.video.height, job.msaa);
  const auto res =
      render::write_run_video(*gl, playback, job.out, job.video, render::video_progress_every_tenth(log, "video"));
  return render::video_summary(res, job.video);
}

}  // namespace magnav::views
