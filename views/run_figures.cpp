#include "views/run_figures.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "core/format.hpp"
#include "render/colormap.hpp"
#include "render/plot.hpp"
#include "render/track_plot.hpp"

namespace magnav::views {

using namespace render;

namespace {

Rgb region_color(RegionKind k) {
  switch (k) {
    case RegionKind::straight:
      return palette::grey;
    case RegionKind::turn90:
      return palette::orange;
    case RegionKind::light_zone:
      return {255, 214, 60};
    case RegionKind::curve:
      return palette::blue;
    case RegionKind::junction:
      return palette::red;
    case RegionKind::branch:
      return palette::green;
    case RegionKind::corner:
      return palette::orange;  // a corner is what a turn90 window holds
  }
  return palette::grey;
}

double region_alpha(RegionKind k) { return k == RegionKind::light_zone ? 0.35 : 0.12; }

bool scored(const AlignedRun& a, std::span<const double> e, std::size_t i) {
  return a.place[i] == Placement::on_track && std::isfinite(e[i]);
}

// The samples of one lap (all of them on an open track) as a line: gaps where a sample is
// not scored, so that the line never bridges a stretch off the track.
void lap_series(const AlignedRun& a, std::span<const double> e, std::size_t end, const Track& t, int lap,
                std::vector<double>& xs, std::vector<double>& ys) {
  xs.clear(), ys.clear();
  bool gap = false;
  for (std::size_t i = 0; i < end; ++i) {
    if (t.closed && a.lap[i] != lap) continue;
    if (!scored(a, e, i)) {
      gap = true;
      continue;
    }
    if (gap && !xs.empty()) xs.push_back(NAN), ys.push_back(NAN);
    gap = false;
    xs.push_back(a.s_in_lap_mm(i));
    ys.push_back(e[i]);
  }
}

// The laps a run drove on the track, each with two samples or more on it (a sample just
// before the start line is no lap of its own to draw or name in the legend).
std::vector<int> laps_of(const AlignedRun& a, const Track& t) {
  if (!t.closed) return {0};
  std::vector<int> laps;
  std::vector<std::size_t> samples;
  for (std::size_t i = 0; i < a.t_s.size(); ++i) {
    if (a.place[i] != Placement::on_track) continue;
    const auto at = std::find(laps.begin(), laps.end(), a.lap[i]);
    if (at == laps.end()) {
      laps.push_back(a.lap[i]);
      samples.push_back(1);
    } else {
      ++samples[static_cast<std::size_t>(at - laps.begin())];
    }
  }
  std::vector<int> drawn;
  for (std::size_t k = 0; k < laps.size(); ++k) {
    if (samples[k] >= 2) drawn.push_back(laps[k]);
  }
  return drawn.empty() ? laps : drawn;
}

double max_abs(std::span<const double> v, std::size_t end) {
  double m = 0;
  for (std::size_t i = 0; i < std::min(end, v.size()); ++i) {
    if (std::isfinite(v[i])) m = std::max(m, std::abs(v[i]));
  }
  return m;
}

// Lengths in mm up to 20 m, in m beyond: a circuit of kilometres reads 1500 m, not 1500000.
struct LengthUnit {
  const char* name;
  double mm;  // millimetres in one unit
};
LengthUnit length_unit_for(double extent_mm) {
  return extent_mm >= 20000.0 ? LengthUnit{"m", 1000.0} : LengthUnit{"mm", 1.0};
}
std::string length_text(double mm, LengthUnit u) {
  return u.mm == 1.0 ? format("%.0f mm", mm) : format("%.1f %s", mm / u.mm, u.name);
}

// The region names along the top of a plot, each over its region's middle, in the first of
// up to kMaxRows rows where it clears the names already there: as many rows as the names
// need (one where they fit, staggered where they crowd). Returns each name's row.
constexpr int kMaxNameRows = 4;
std::vector<int> region_name_rows(const Canvas& c, const std::vector<std::string>& names,
                                  const std::vector<double>& x_px, double size_px) {
  std::vector<int> rows(names.size(), 0);
  std::vector<double> right_edge(kMaxNameRows, -1e300);
  const double pad = size_px * 0.6;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double half = 0.5 * c.text_width(names[k], size_px);
    const double x = c.anchor_inside({x_px[k], size_px}, names[k], size_px, Align::center).x;
    int row = 0;
    while (row < kMaxNameRows - 1 && right_edge[static_cast<std::size_t>(row)] + pad > x - half) ++row;
    rows[k] = row;
    right_edge[static_cast<std::size_t>(row)] = std::max(right_edge[static_cast<std::size_t>(row)], x + half);
  }
  return rows;
}

std::string title_of(const char* what, const std::vector<RunSeries>& runs) {
  return runs.size() == 1 ? std::string(what) + ": " + runs[0].name
                          : std::string(what) + ": " + std::to_string(runs.size()) + " runs";
}

}  // namespace

bool has_pose(const RunSeries& r) { return !r.aligned->pose_mm.empty(); }

bool has_pitch(const RunSeries& r) {
  return std::any_of(r.aligned->pitch_deg.begin(), r.aligned->pitch_deg.end(),
                     [](double p) { return std::isfinite(p); });
}

void draw_error_vs_distance(Canvas& c, const Track& track, const std::vector<RunSeries>& runs) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), left = st.font_px * 4.2;
  c.text({st.font_px * 0.5, st.font_px * 1.3}, title_of("Lateral error along the track", runs), st.font_px,
         palette::black, Align::left, false, true);
  const LengthUnit unit = length_unit_for(track.length_mm);
  // The region names in as many rows as they need, the plot below them.
  const double plot_w = W - left - st.font_px * 1.2;
  std::vector<std::string> names;
  std::vector<double> name_x;
  for (const TrackRegion& reg : track.regions) {
    names.push_back(reg.name);
    name_x.push_back(left + plot_w * 0.5 * (reg.s_start_mm + reg.s_end_mm) / track.length_mm);
  }
  const std::vector<int> name_rows = region_name_rows(c, names, name_x, st.small_px);
  const int rows = names.empty() ? 0 : 1 + *std::max_element(name_rows.begin(), name_rows.end());
  const double top = st.font_px * 3.6 + st.small_px * 1.15 * (std::max(rows, 2) - 2);
  Plot p(c, {left, top, plot_w, H - top - st.font_px * 3.2}, st);
  double ylim = 2.0;
  for (const RunSeries& r : runs) {
    const std::size_t end = r.metrics->scored_end;
    ylim = std::max(ylim, max_abs(r.aligned->e_mm, end) * 1.15);
    if (runs.size() == 1) ylim = std::max(ylim, max_abs(r.aligned->e_other_mm, end) * 1.15);
  }
  p.set_limits(0, track.length_mm, -ylim, ylim);
  p.set_tick_units(unit.mm, 1.0);
  // Regions under everything, their names along the top.
  for (std::size_t k = 0; k < track.regions.size(); ++k) {
    const TrackRegion& reg = track.regions[k];
    p.shade_x(reg.s_start_mm, reg.s_end_mm, region_color(reg.kind), region_alpha(reg.kind));
    const cv::Point2d at{name_x[k], p.frame().y - st.small_px * (0.35 + 1.15 * static_cast<double>(name_rows[k]))};
    c.text(c.anchor_inside(at, reg.name, st.small_px, Align::center), reg.name, st.small_px, palette::black,
           Align::center);
  }
  p.axes(std::string(track.closed ? "distance along the lap (" : "distance along the track (") + unit.name + ")",
         "lateral error (mm, + left)");
  std::vector<double> xs, ys;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunSeries& r = runs[k];
    const std::size_t end = r.metrics->scored_end;
    const std::vector<int> laps = laps_of(*r.aligned, track);
    for (std::size_t l = 0; l < laps.size(); ++l) {
      lap_series(*r.aligned, r.aligned->e_mm, end, track, laps[l], xs, ys);
      const bool by_lap = runs.size() == 1 && laps.size() > 1;
      const std::string label = runs.size() > 1 ? (l == 0 ? r.name : std::string())
                                : by_lap        ? format("lap %d", laps[l])
                                                : std::string(channel_name(r.aligned->channel)) + " error";
      p.line(xs, ys, palette::cycle(by_lap ? static_cast<int>(l) : static_cast<int>(k)), label);
    }
    if (runs.size() == 1 && !r.aligned->e_other_mm.empty() && laps.size() == 1) {
      lap_series(*r.aligned, r.aligned->e_other_mm, end, track, laps[0], xs, ys);
      p.line(xs, ys, palette::orange, std::string(channel_name(*r.aligned->other_channel)) + " error", 0.5);
    }
  }
  if (runs.size() == 1) {
    // The largest |error| of each region, where it happened.
    const AlignedRun& a = *runs[0].aligned;
    const std::size_t end = runs[0].metrics->scored_end;
    for (const TrackRegion& reg : track.regions) {
      double best = -1, bs = 0, be = 0;
      for (std::size_t i = 0; i < end; ++i) {
        if (!scored(a, a.e_mm, i)) continue;
        const double s = a.s_in_lap_mm(i);
        if (region_holds(reg, s, track.length_mm) && std::abs(a.e_mm[i]) > best)
          best = std::abs(a.e_mm[i]), bs = s, be = a.e_mm[i];
      }
      if (best >= 0) p.marker(bs, be, palette::red, format("%.1f", best));
    }
  }
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunMetrics& m = *runs[k].metrics;
    if (m.status != RunStatus::completed && !track.closed) {
      p.vline(m.distance_mm, runs.size() == 1 ? palette::red : palette::cycle(static_cast<int>(k)),
              std::string(m.status == RunStatus::fell ? "fell" : "lost") + " at " + length_text(m.distance_mm, unit),
              false, static_cast<double>(k));
    }
  }
  p.legend(Corner::top_right);
}

std::vector<const Track*> floor_lines(const Track& layout) {
  if (layout.branches.empty()) return {};
  std::vector<const Track*> lines = {&layout};
  for (const TrackBranch& b : layout.branches) lines.push_back(&b.path);
  return lines;
}

namespace {

// The plot's limits: the track, the floor's other lines and every run's path, with a margin.
// The overlay's extent (mm): the track, its light zones, the floor's other lines and the
// runs' poses, with a margin for the line's bands and the region names.
struct Extent {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
};
Extent overlay_extent(const Track& track, const std::vector<RunSeries>& runs, const std::vector<const Track*>& floor) {
  Extent e;
  const auto grow = [&](Vec2 q) {
    e.x0 = std::min(e.x0, q.x_mm), e.x1 = std::max(e.x1, q.x_mm), e.y0 = std::min(e.y0, q.y_mm),
    e.y1 = std::max(e.y1, q.y_mm);
  };
  for (const Vec2& q : track_polyline(track, 20)) grow(q);
  for (const LightZone& z : track.light_zones) {
    grow({z.centre.x_mm - z.radius_mm, z.centre.y_mm - z.radius_mm});
    grow({z.centre.x_mm + z.radius_mm, z.centre.y_mm + z.radius_mm});
  }
  for (const Track* t : floor) {
    for (const Vec2& q : track_polyline(*t, 20)) grow(q);
  }
  for (const RunSeries& r : runs) {
    for (const Vec2& q : r.aligned->pose_mm) {
      if (std::isfinite(q.x_mm) && std::isfinite(q.y_mm)) grow(q);
    }
  }
  constexpr double kMarginMm = 80;
  return {e.x0 - kMarginMm, e.x1 + kMarginMm, e.y0 - kMarginMm, e.y1 + kMarginMm};
}

// Where the overlay's plot goes on a W x H canvas (the colour bar of one run, or the
// legend of several, to its right).
cv::Rect2d overlay_plot_box(double W, double H, double m, bool one) {
  return {m * 4.6, m * 2.2, W - m * (one ? 10.0 : 5.6), H - m * 5.4};
}

void fit_overlay_limits(Plot& p, const Track& track, const std::vector<RunSeries>& runs,
                        const std::vector<const Track*>& floor) {
  const Extent e = overlay_extent(track, runs, floor);
  set_equal_aspect_limits(p, e.x0, e.x1, e.y0, e.y1);
}

// Regions as coloured bands along the line, named beside their middle (one side, then the
// other, so that overlapping regions keep their names apart).
void draw_region_bands(Plot& p, const Track& track) {
  const double mm = p.px(1) - p.px(0);
  for (std::size_t ri = 0; ri < track.regions.size(); ++ri) {
    const TrackRegion& reg = track.regions[ri];
    std::vector<cv::Point2d> band;
    for (double s = reg.s_start_mm; s <= reg.s_end_mm + 1e-9;
         s += std::max(2.0, (reg.s_end_mm - reg.s_start_mm) / 200)) {
      const Vec2 q = track_pose_at(track, s).position;
      band.emplace_back(p.px(q.x_mm), p.py(q.y_mm));
    }
    const Rgb col = region_color(reg.kind);
    const Rgb pale{static_cast<uint8_t>(255 - (255 - col.r) / 3), static_cast<uint8_t>(255 - (255 - col.g) / 3),
                   static_cast<uint8_t>(255 - (255 - col.b) / 3)};
    p.draw_in(Layer::shading, [band, pale, w = std::max(6.0, 5 * track.line_width_mm * mm)](Canvas& cv) {
      cv.polyline(band, pale, w);
    });
    const Pose2 mid = track_pose_at(track, 0.5 * (reg.s_start_mm + reg.s_end_mm));
    const double side = ri % 2 == 0 ? 1.0 : -1.0;
    const Vec2 at = mid.position + side * (4 * track.line_width_mm + 25) * left_normal(mid.heading_rad);
    p.label_near({p.px(at.x_mm), p.py(at.y_mm)}, reg.name, palette::black, Align::center);
  }
}

// One run's scored path coloured by |error| (48 bands of the colour map, a polyline each
// stretch of one band), gaps where a sample is not scored.
void draw_path_by_error(Plot& p, const AlignedRun& a, std::size_t end, double emax, double width) {
  std::vector<cv::Point2d> run_pts;
  int band = -1;
  const auto flush = [&]() {
    if (run_pts.size() > 1) {
      p.note_data_line(run_pts);
      p.draw_in(Layer::data, [pts = run_pts, col = viridis((band + 0.5) / 48.0), width](Canvas& cv) {
        cv.polyline(pts, col, width);
      });
    }
    run_pts.clear();
  };
  for (std::size_t i = 0; i < end; ++i) {
    if (!scored(a, a.e_mm, i)) {
      flush();
      band = -1;
      continue;
    }
    const int b = std::min(47, static_cast<int>(std::abs(a.e_mm[i]) / emax * 48));
    const cv::Point2d q{p.px(a.pose_mm[i].x_mm), p.py(a.pose_mm[i].y_mm)};
    if (b != band && !run_pts.empty()) {
      const cv::Point2d last = run_pts.back();
      flush();
      run_pts.push_back(last);
    }
    band = b;
    run_pts.push_back(q);
  }
  flush();
}

// Start, end and, for a run that did not complete, its last scored sample: where the loss
// began or the fall happened.
void mark_run_ends(Plot& p, const AlignedRun& a, const RunMetrics& met, bool labelled) {
  const auto first = std::find(a.place.begin(), a.place.end(), Placement::on_track) - a.place.begin();
  std::size_t last = a.t_s.size();
  while (last > 0 && a.place[last - 1] != Placement::on_track) --last;
  if (static_cast<std::size_t>(first) < a.t_s.size()) {
    const Vec2 s0 = a.pose_mm[static_cast<std::size_t>(first)], s1 = a.pose_mm[last - 1];
    // A loop driven whole ends where it started: one mark for both, named so.
    const bool together = std::hypot(p.px(s1.x_mm) - p.px(s0.x_mm), p.py(s1.y_mm) - p.py(s0.y_mm)) < 12.0;
    p.marker(s0.x_mm, s0.y_mm, palette::green, labelled ? (together ? "start, end" : "start") : "");
    if (!together) p.marker(s1.x_mm, s1.y_mm, palette::black, labelled ? "end" : "");
  }
  if (met.status != RunStatus::completed && met.samples_scored > 0) {
    std::size_t at = met.scored_end;
    while (at > 0 && a.place[at - 1] != Placement::on_track) --at;
    --at;
    p.marker(a.pose_mm[at].x_mm, a.pose_mm[at].y_mm, palette::red, met.status == RunStatus::fell ? "fell" : "lost");
  }
}

}  // namespace

int overlay_height_px(const Track& track, const std::vector<RunSeries>& runs, const std::vector<const Track*>& floor,
                      int width_px) {
  const double m = PlotStyle::for_width(width_px).font_px;
  const Extent e = overlay_extent(track, runs, floor);
  const cv::Rect2d box = overlay_plot_box(width_px, 0, m, runs.size() == 1);
  const double h = box.width * (e.y1 - e.y0) / (e.x1 - e.x0) + m * 5.4;
  return static_cast<int>(std::lround(std::clamp(h, 0.5 * width_px, 1.25 * width_px)));
}

void draw_overlay(Canvas& c, const Track& track, const std::vector<RunSeries>& runs,
                  const std::vector<const Track*>& floor) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px;
  const bool one = runs.size() == 1;
  c.text({m * 0.5, m * 1.3}, title_of("Path over the track", runs), st.font_px, palette::black, Align::left, false,
         true);
  Plot p(c, overlay_plot_box(W, H, m, one), st);
  fit_overlay_limits(p, track, runs, floor);
  const Extent e = overlay_extent(track, runs, floor);
  const LengthUnit unit = length_unit_for(std::max(e.x1 - e.x0, e.y1 - e.y0));
  p.set_tick_units(unit.mm, unit.mm);
  p.axes(std::string("x (") + unit.name + ")", std::string("y (") + unit.name + ")");
  draw_light_zones(p, track);
  const double mm = p.px(1) - p.px(0);
  draw_region_bands(p, track);
  for (const Track* t : floor) draw_track_line(p, *t, {215, 215, 215}, std::max(2.0, t->line_width_mm * mm));
  draw_track_line(p, track, {150, 150, 150}, std::max(2.0, track.line_width_mm * mm));
  double emax = 1.0;
  for (const RunSeries& r : runs) emax = std::max(emax, max_abs(r.aligned->e_mm, r.metrics->scored_end));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const AlignedRun& a = *runs[k].aligned;
    const std::size_t end = runs[k].metrics->scored_end;
    // After the run's end (a loss, a fall) the path goes on faint: where it went, unscored.
    std::vector<double> after_x, after_y;
    for (std::size_t i = end > 0 ? end - 1 : 0; i < a.t_s.size(); ++i) {
      const bool ok = a.place[i] != Placement::no_position;
      after_x.push_back(ok ? a.pose_mm[i].x_mm : NAN);
      after_y.push_back(ok ? a.pose_mm[i].y_mm : NAN);
    }
    if (after_x.size() > 1) p.line(after_x, after_y, {190, 190, 190}, "", 0.6, true);
    if (one) {
      draw_path_by_error(p, a, end, emax, st.line_px * 1.2);
    } else {
      std::vector<double> xs, ys;
      for (std::size_t i = 0; i < end; ++i) {
        const bool ok = a.place[i] == Placement::on_track;
        xs.push_back(ok ? a.pose_mm[i].x_mm : NAN);
        ys.push_back(ok ? a.pose_mm[i].y_mm : NAN);
      }
      p.line(xs, ys, palette::cycle(static_cast<int>(k)), runs[k].name, 0.8);
    }
    mark_run_ends(p, a, *runs[k].metrics, one);
  }
  if (one) {
    draw_color_bar(c, {W - m * 4.6, m * 2.2 + (H - m * 5.4) * 0.15, m * 0.9, (H - m * 5.4) * 0.7}, 0, emax,
                   "|lateral error| (mm)", st);
  } else {
    p.legend(Corner::top_right);
  }
}

void draw_pitch(Canvas& c, const std::vector<RunSeries>& runs) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), left = st.font_px * 4.2;
  c.text({st.font_px * 0.5, st.font_px * 1.3}, title_of("Pitch over the run", runs), st.font_px, palette::black,
         Align::left, false, true);
  Plot p(c, {left, st.font_px * 2.4, W - left - st.font_px * 1.2, H - st.font_px * 5.6}, st);
  double t1 = 1, lim = 0.5;
  for (const RunSeries& r : runs) {
    if (!has_pitch(r)) continue;
    t1 = std::max(t1, r.aligned->t_s.back() - r.aligned->t_s.front());
    lim = std::max(lim, max_abs(r.aligned->pitch_deg, r.aligned->pitch_deg.size()) * 1.15);
  }
  p.set_limits(0, t1, -lim, lim);
  p.axes("time (s)", "pitch (deg)");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunSeries& r = runs[k];
    if (!has_pitch(r)) continue;
    std::vector<double> ts;
    for (double t : r.aligned->t_s) ts.push_back(t - r.aligned->t_s.front());
    const std::string label =
        runs.size() > 1 ? r.name : format("pitch (std %.2f deg)", r.metrics->pitch_std_deg.value_or(NAN));
    const std::vector<double> pitch(r.aligned->pitch_deg.begin(), r.aligned->pitch_deg.end());
    p.line(ts, pitch, palette::cycle(static_cast<int>(k)), label);
  }
  p.legend(Corner::top_right);
}

}  // namespace magnav::views
