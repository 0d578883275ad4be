#include "core/format.hpp"
#include "render/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.hpp"
#include "firmware/hall_estimator.hpp"
#include "render/plot.hpp"
#include "render/scene.hpp"
#include "sim/strip_field.hpp"

namespace magnav::render {

namespace {

RobotLook look_of(const sim::Scenario& sc) {
  RobotLook k;
  k.wheel_radius_mm = sc.robot.plant.wheel_radius_m * 1000;
  k.track_width_mm = sc.robot.plant.track_width_m * 1000;
  k.lookahead_mm = sc.robot.geometry.lookahead_mm;
  k.sensor_height_mm = sc.robot.geometry.mount_height_mm;
  k.magnetic = sc.robot.firmware.modality == static_cast<int32_t>(fw::Modality::hall);
  return k;
}

// Data limits that keep one millimetre the same on both axes of a frame.
void equal_aspect(Plot& p, double x0, double x1, double y0, double y1) {
  const cv::Rect2d f = p.frame();
  const double sx = (x1 - x0) / f.width, sy = (y1 - y0) / f.height, k = std::max(sx, sy);
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  p.set_limits(cx - k * f.width / 2, cx + k * f.width / 2, cy - k * f.height / 2, cy + k * f.height / 2);
}

void draw_track_line(Plot& p, Canvas& c, const Track& t, Rgb col, double width_px) {
  std::vector<cv::Point2d> pts;
  for (const Vec2& q : track_polyline(t, 5.0)) pts.emplace_back(p.px(q.x_mm), p.py(q.y_mm));
  c.polyline(pts, col, width_px);
}

void draw_light_zones(Plot& p, Canvas& c, const Track& t) {
  for (const LightZone& z : t.light_zones) {
    std::vector<cv::Point2d> disc;
    for (int i = 0; i < 72; ++i) {
      const double a = i * 2 * kPi / 72;
      disc.emplace_back(p.px(z.centre.x_mm + z.radius_mm * std::cos(a)), p.py(z.centre.y_mm + z.radius_mm * std::sin(a)));
    }
    c.fill_polygon(disc, {255, 214, 60}, 0.35);
  }
}

}  // namespace

void write_figure(const std::string& dir, const std::string& name, int w, int h, const std::shared_ptr<Font>& font,
                  const std::function<void(Canvas&)>& draw) {
  RasterCanvas raster(w, h, font);
  draw(raster);
  std::vector<uchar> png;
  cv::imencode(".png", raster.mat(), png);
  write_file_atomically(dir + "/" + name + ".png", std::string(png.begin(), png.end()));
  SvgCanvas svg(w, h, font);
  draw(svg);
  write_file_atomically(dir + "/" + name + ".svg", svg.str());
}

void draw_fig5_hall_array(Canvas& c, const sim::Scenario& sc) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const sim::SensorGeometry& g = sc.robot.geometry;
  const sim::HallSensorParams& hp = sc.robot.hall;
  const double gap = g.mount_height_mm - sc.environment.strip.thickness_mm;
  const double sens = hp.sensitivity_mv_per_g_5v * 1e-3 * hp.supply_v / 5.0, null = hp.supply_v / 2;
  // Nominal sensors (no spread, no noise): what the formula sees in principle.
  std::vector<double> u, est_raw, est_cal;
  std::vector<std::vector<double>> volts(static_cast<std::size_t>(g.hall_channels));
  fw::HallParams raw_p = sc.robot.firmware.hall, cal_p = sc.robot.firmware.hall;
  raw_p.mode = static_cast<int32_t>(fw::HallMode::raw);
  cal_p.mode = static_cast<int32_t>(fw::HallMode::calibrated);
  const double peak = sim::strip_bz_gauss(sc.environment.strip, 0.0, gap);
  for (int i = 0; i < g.hall_channels; ++i) {
    cal_p.null_v[i] = static_cast<float>(null);
    cal_p.gain_per_v[i] = static_cast<float>(1.0 / (sens * peak));
  }
  fw::HallEstimator raw, cal;
  raw.configure(raw_p);
  cal.configure(cal_p);
  for (double x = -30; x <= 30.001; x += 0.25) {
    float v[fw::kMaxHallChannels];
    for (int i = 0; i < g.hall_channels; ++i) {
      v[i] = static_cast<float>(null + sens * sim::strip_bz_gauss(sc.environment.strip, g.hall_positions_mm[i] - x, gap));
      volts[static_cast<std::size_t>(i)].push_back(v[i]);
    }
    u.push_back(x);
    est_raw.push_back(raw.update(v).line_mm);
    fw::LineEstimate e = cal.update(v);
    est_cal.push_back(e.present ? e.line_mm : NAN);
  }
  const double W = c.width(), H = c.height(), left = st.font_px * 4.2, right = st.font_px * 0.8;
  Plot top(c, {left, st.font_px * 1.6, W - left - right, H * 0.40}, st);
  double vmin = 1e9, vmax = -1e9;
  for (const auto& ch : volts) for (double v : ch) vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  top.set_limits(-30, 30, vmin - 0.01, vmax + 0.02);
  const Rgb colors[] = {palette::blue, palette::orange, palette::green, palette::red, palette::purple, palette::brown,
                        palette::grey, palette::black};
  for (int i = 0; i < g.hall_channels; ++i) {
    top.line(u, volts[static_cast<std::size_t>(i)], colors[i % 8], "V" + std::to_string(i + 1) + " at x = " + format("%.0f mm", g.hall_positions_mm[i]));
  }
  top.axes("", "SS49E output (V)", "(a) Five Hall voltages vs lateral offset of the strip");
  top.legend();
  Plot bottom(c, {left, H * 0.40 + st.font_px * 4.4, W - left - right, H * 0.60 - st.font_px * 7.6}, st);
  bottom.set_limits(-30, 30, -25, 25);
  bottom.line({-30, 30}, {-30, 30}, palette::grey, "true offset", 0.7, true);
  bottom.line(u, est_cal, palette::blue, "E_pos, calibrated (null and gain per sensor)");
  bottom.line(u, est_raw, palette::red, "E_pos as printed (raw volts)");
  bottom.axes("line offset under the array (mm, + left)", "E_pos (mm)", "(b) Weighted-average position");
  bottom.legend(Corner::top_left);
}

void draw_fig6_track(Canvas& c, const Track& t) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px;
  Plot p(c, {m, m * 1.8, W - 2 * m, H - 3 * m}, st);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const Vec2& q : track_polyline(t, 20)) x0 = std::min(x0, q.x_mm), x1 = std::max(x1, q.x_mm), y0 = std::min(y0, q.y_mm), y1 = std::max(y1, q.y_mm);
  for (const LightZone& z : t.light_zones) y1 = std::max(y1, z.centre.y_mm + z.radius_mm), x1 = std::max(x1, z.centre.x_mm + z.radius_mm);
  equal_aspect(p, x0 - 250, x1 + 520, y0 - 120, y1 + 80);
  draw_light_zones(p, c, t);
  draw_track_line(p, c, t, palette::black, std::max(2.0, t.line_width_mm * (p.px(1) - p.px(0))));
  for (const LightZone& z : t.light_zones) {
    c.text({p.px(z.centre.x_mm), p.py(z.centre.y_mm + z.radius_mm) - st.small_px * 0.4},
           z.name + ": " + format("%.0f", z.lux) + " lux", st.small_px, palette::brown, Align::center);
  }
  for (const TrackPiece& piece : t.pieces) {
    const Vec2 a = piece.start.position;
    if (piece.kind == PieceKind::vertex) {
      p.marker(a.x_mm, a.y_mm, palette::red, format("90° vertex, s = %.0f mm", piece.s_start_mm));
    } else if (piece.kind == PieceKind::arc) {
      const Pose2 mid = track_pose_at(t, (piece.s_start_mm + piece.s_end_mm) / 2);
      c.text({p.px(mid.position.x_mm) + st.small_px * 0.6, p.py(mid.position.y_mm)},
             format("semicircle r = %.1f mm", piece.radius_mm), st.small_px, palette::blue, Align::left);
      c.text({p.px(mid.position.x_mm) + st.small_px * 0.6, p.py(mid.position.y_mm) + st.small_px * 1.2},
             format("s = %.0f", piece.s_start_mm) + format("-%.0f mm", piece.s_end_mm), st.small_px, palette::blue, Align::left);
    } else {
      const Pose2 mid = track_pose_at(t, (piece.s_start_mm + piece.s_end_mm) / 2);
      const Vec2 n = left_normal(mid.heading_rad);
      const double off = piece.s_end_mm - piece.s_start_mm > 200 ? -60 : 45;
      c.text({p.px(mid.position.x_mm + off * n.x_mm), p.py(mid.position.y_mm + off * n.y_mm) + st.small_px * 0.35},
             format("%.0f mm", piece.s_end_mm - piece.s_start_mm), st.small_px, palette::black, Align::center);
    }
  }
  p.marker(t.start.position.x_mm, t.start.position.y_mm, palette::green, "start");
  const Pose2 end = track_pose_at(t, t.length_mm);
  p.marker(end.position.x_mm, end.position.y_mm, palette::green, format("end, %.0f mm", t.length_mm));
  c.text({m, m * 1.2}, format("Benchmark track: %.0f mm wide line", t.line_width_mm) + format(", %.0f mm long", t.length_mm),
         st.font_px, palette::black, Align::left, false, true);
  // Scale bar: 200 mm.
  const double sb = p.px(200) - p.px(0), bx = p.frame().x + st.font_px, by = p.frame().y + p.frame().height - st.font_px;
  c.polyline({{bx, by}, {bx + sb, by}}, palette::black, st.line_px);
  c.text({bx + sb / 2, by - st.small_px * 0.4}, "200 mm", st.small_px, palette::black, Align::center);
}

void draw_fig8_timeline(Canvas& c, const sim::Trace& dual, const sim::Trace& single, int64_t w0) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), left = st.font_px * 5.2, right = st.font_px;
  const double span_ms = 60.0;
  auto panel = [&](const sim::Trace& tr, double top, double height, const std::string& title, int rows) {
    Plot p(c, {left, top, W - left - right, height}, st);
    p.set_limits(0, span_ms, 0, rows);
    std::vector<double> ticks;
    std::vector<std::string> labels;
    for (int r = 0; r < rows; ++r) {
      ticks.push_back(rows - r - 0.5);
      labels.push_back(r == 0 ? "core 0" : "core 1");
    }
    p.set_y_ticks(ticks, labels);
    const int64_t start = tr.spans.empty() ? w0 : tr.spans.front().start_us;
    for (const sim::TaskSpan& s : tr.spans) {
      const double a = static_cast<double>(s.start_us - start) / 1000.0, b = static_cast<double>(s.end_us - start) / 1000.0;
      if (b < 0 || a > span_ms) continue;
      const double row = rows - s.core - 1;
      const Rgb col = s.task == sim::TaskId::balance ? palette::blue : palette::orange;
      c.rect({p.px(std::max(0.0, a)), p.py(row + 0.8), p.px(std::min(span_ms, b)) - p.px(std::max(0.0, a)), p.py(row + 0.2) - p.py(row + 0.8)}, col, 0.9);
    }
    for (const sim::QueueEvent& e : tr.queue) {
      const double t = static_cast<double>(e.t_us - start) / 1000.0;
      if (t < 0 || t > span_ms) continue;
      const double row = e.send ? rows - (rows > 1 ? 2 : 1) : rows - 1;
      const double y = e.send ? p.py(row + 0.1) : p.py(row + 0.9);
      const double s = st.small_px * 0.35;
      c.fill_polygon({{p.px(t) - s, y - s}, {p.px(t) + s, y - s}, {p.px(t), y + s}}, e.send ? palette::red : palette::green);
    }
    p.axes("time (ms)", "", title);
  };
  const double ph = (H - st.font_px * 9.5) / 2;
  panel(dual, st.font_px * 1.8, ph, "(a) Dual core: balance 200 Hz on core 0, navigation 50 Hz on core 1", 2);
  panel(single, st.font_px * 6.2 + ph, ph * 0.6, "(b) Single core: navigation inside the balance loop", 1);
  // Key.
  const double ky = H - st.font_px * 0.9;
  double kx = left;
  for (auto [col, label] : {std::pair{palette::blue, "balance task"}, std::pair{palette::orange, "navigation task (ADC polling)"},
                            std::pair{palette::red, "xQueueSend"}, std::pair{palette::green, "xQueueReceive"}}) {
    c.rect({kx, ky - st.small_px * 0.8, st.small_px, st.small_px * 0.8}, col, 0.9);
    c.text({kx + st.small_px * 1.4, ky}, label, st.small_px, palette::black, Align::left);
    kx += st.small_px * 2.2 + c.text_width(label, st.small_px);
  }
}

void draw_run_figure(Canvas& c, const RunData& r, const std::vector<std::pair<cv::Mat, std::string>>& frames, bool ir,
                     double ylim) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px * 0.6;
  // Top: the physical sequence.
  const double n = static_cast<double>(frames.size());
  const double fw = (W - m * (n + 1)) / n, fh = fw * 0.75;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double x = m + static_cast<double>(i) * (fw + m);
    c.image({x, st.font_px * 1.8, fw, fh}, frames[i].first);
    c.rect_outline({x, st.font_px * 1.8, fw, fh}, palette::grey, st.axis_px * 0.6);
    // Captions are "t = ..., s = ...": one part a line, so neighbours never collide.
    const std::string& cap = frames[i].second;
    const auto comma = cap.find(", ");
    c.text({x + fw / 2, st.font_px * 1.8 + fh + st.small_px * 1.15}, cap.substr(0, comma), st.small_px, palette::black, Align::center);
    if (comma != std::string::npos) {
      c.text({x + fw / 2, st.font_px * 1.8 + fh + st.small_px * 2.35}, cap.substr(comma + 2), st.small_px, palette::black, Align::center);
    }
  }
  c.text({m, st.font_px * 1.25}, ir ? "(a) Physical sequence: IR robot, 12,000 lux at the second vertex"
                                    : "(a) Physical sequence: magnetic robot through the light zone and the curve",
         st.font_px, palette::black, Align::left, false, true);
  const double top = st.font_px * 1.8 + fh + st.small_px * 3.8 + st.font_px * 1.4;
  const double left = st.font_px * 4.2;
  Plot p(c, {left, top, W - left - st.font_px * 1.5, H - top - st.font_px * 3.2}, st);
  const double xmax = ir ? std::max(1000.0, r.metrics.max_s_mm + 150) : r.scenario.track.length_mm;
  p.set_limits(0, xmax, -ylim, ylim);
  for (const TrackRegion& reg : r.scenario.track.regions) {
    if (reg.kind == RegionKind::light_zone && reg.s_start_mm < xmax) p.shade_x(reg.s_start_mm, std::min(xmax, reg.s_end_mm), {255, 214, 60}, 0.35, "light zone (12,000 lux)");
    if (reg.kind == RegionKind::curve && reg.s_start_mm < xmax) p.shade_x(reg.s_start_mm, std::min(xmax, reg.s_end_mm), palette::blue, 0.10, "continuous curve");
  }
  for (const TrackPiece& piece : r.scenario.track.pieces) {
    if (piece.kind == PieceKind::vertex && piece.s_start_mm < xmax) p.vline(piece.s_start_mm, palette::grey, format("90° at %.0f", piece.s_start_mm));
  }
  std::vector<double> s, e_true, e_est;
  const auto* est = r.run.telemetry.column("e_est_mm");
  const std::size_t used = std::min(r.aligned.s_mm.size(), est ? est->size() : 0);
  for (std::size_t i = 0; i < used; ++i) {
    s.push_back(r.aligned.s_mm[i]);
    e_true.push_back(r.aligned.e_true_mm.empty() ? r.aligned.e_mm[i] : r.aligned.e_true_mm[i]);
    e_est.push_back((*est)[i]);
  }
  if (ir) {
    p.step(s, e_est, palette::orange,
           format("IR state x %.0f mm (belief)", r.scenario.robot.firmware.ir.error_step_mm));
    p.line(s, e_true, palette::black, "true error", 0.6);
  } else {
    p.line(s, e_true, palette::blue, "true lateral error");
    p.line(s, e_est, palette::orange, "estimated (weighted average)", 0.5);
  }
  // Landmarks from the data: the first turn's largest overshoot, and the loss.
  double best = 0, best_s = 0, best_e = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] < 354 || s[i] > 654) continue;
    if (std::abs(e_true[i]) > best) best = std::abs(e_true[i]), best_s = s[i], best_e = e_true[i];
  }
  if (best > 0) p.marker(best_s, std::clamp(best_e, -ylim, ylim), palette::red, format("overshoot %.1f mm", best) + format(" at %.0f mm", best_s));
  if (r.metrics.status != "completed") {
    p.vline(r.metrics.distance_mm, palette::red, format("track lost at %.0f mm", r.metrics.distance_mm), false, 1.0);
  }
  p.axes("distance travelled along the track (mm)", "lateral error (mm)",
         ir ? "(b) Telemetry: discrete IR error state vs distance" : "(b) Telemetry: error over the whole 2742 mm, same scale as Fig. 9");
  // Short labels: the IR legend must end before the first turn's overshoot at ~440 mm.
  p.legend(ir ? Corner::bottom_left : Corner::top_right);
}

void draw_trajectories(Canvas& c, const Track& t, const std::vector<const RunData*>& runs, const std::vector<std::string>& names) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px;
  Plot p(c, {m * 4.6, m * 1.8, W - m * 5.6, H - m * 5}, st);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const Vec2& q : track_polyline(t, 20)) x0 = std::min(x0, q.x_mm), x1 = std::max(x1, q.x_mm), y0 = std::min(y0, q.y_mm), y1 = std::max(y1, q.y_mm);
  equal_aspect(p, x0 - 150, x1 + 250, y0 - 150, y1 + 250);
  draw_light_zones(p, c, t);
  draw_track_line(p, c, t, {170, 170, 170}, std::max(2.0, t.line_width_mm * (p.px(1) - p.px(0))));
  const Rgb cols[] = {palette::orange, palette::blue, palette::green, palette::red};
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto* sx = runs[k]->run.telemetry.column("sx_mm");
    const auto* sy = runs[k]->run.telemetry.column("sy_mm");
    if (!sx || !sy) continue;
    std::vector<double> xs(sx->begin(), sx->end()), ys(sy->begin(), sy->end());
    p.line(xs, ys, cols[k % 4], names[k] + ": leading sensor path", 0.8);
  }
  p.axes("x (mm)", "y (mm)", "Paths of the leading sensor over the track");
  p.legend();
}

void draw_table(Canvas& c, const ResultsTable& t) {
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), m = st.font_px * 0.6, row = st.font_px * 1.55;
  double first = c.text_width("Performance Metric", st.font_px, true);
  for (const auto& name : t.metric_names) first = std::max(first, c.text_width(name, st.font_px));
  first += 2 * m;
  const double col = (W - 2 * m - first) / static_cast<double>(std::max<std::size_t>(1, t.run_names.size()));
  double y = m + st.font_px * 1.3;
  c.text({m, y}, "TABLE I. Comparative performance metrics (from the simulated runs)", st.font_px, palette::black, Align::left, false, true);
  y += row * 0.6;
  auto hline = [&](double yy) { c.polyline({{m, yy}, {W - m, yy}}, palette::black, st.axis_px); };
  hline(y);
  y += row;
  c.text({2 * m, y - row * 0.3}, "Performance Metric", st.font_px, palette::black, Align::left, false, true);
  for (std::size_t k = 0; k < t.run_names.size(); ++k) {
    c.text({m + first + col * (static_cast<double>(k) + 0.5), y - row * 0.3}, t.run_names[k], st.font_px, palette::black, Align::center, false, true);
  }
  hline(y);
  for (std::size_t r = 0; r < t.metric_names.size(); ++r) {
    y += row;
    if (r % 2 == 1) c.rect({m, y - row, W - 2 * m, row}, {244, 244, 244});
    c.text({2 * m, y - row * 0.3}, t.metric_names[r], st.font_px, palette::black, Align::left);
    for (std::size_t k = 0; k < t.cells[r].size(); ++k) {
      c.text({m + first + col * (static_cast<double>(k) + 0.5), y - row * 0.3}, t.cells[r][k], st.font_px, palette::black, Align::center);
    }
  }
  hline(y);
}

std::vector<std::pair<cv::Mat, std::string>> filmstrip(OffscreenGl& gl, const RunData& r, const std::vector<double>& s_mm,
                                                       bool magnetic, int frame_px) {
  std::vector<std::pair<cv::Mat, std::string>> out;
  SceneRenderer scene(gl, r.scenario.track, magnetic);
  const auto poses = poses_from_telemetry(r.run.telemetry);
  const RobotLook look = look_of(r.scenario);
  const auto* sx = r.run.telemetry.column("sx_mm");
  const auto* sy = r.run.telemetry.column("sy_mm");
  for (double target : s_mm) {
    std::size_t best = 0;
    double err = 1e18;
    for (std::size_t i = 0; i < r.aligned.s_mm.size() && i < poses.size(); ++i) {
      if (std::abs(r.aligned.s_mm[i] - target) < err) err = std::abs(r.aligned.s_mm[i] - target), best = i;
    }
    if (poses.empty()) break;
    best = std::min(best, poses.size() - 1);
    std::vector<Vec2> path;
    for (std::size_t i = 0; i <= best; i += 4) path.push_back({(*sx)[i], (*sy)[i]});
    const RobotPose& pose = poses[best];
    cv::Mat img = scene.render(top_camera_at({pose.x_mm, pose.y_mm}, 700, gl.width(), gl.height()), pose, look, path);
    cv::Mat small;
    cv::resize(img, small, {frame_px, frame_px * gl.height() / gl.width()}, 0, 0, cv::INTER_AREA);
    const double t = r.run.telemetry.columns[0][best];
    out.emplace_back(small, format("t = %.1f s", t) + format(", s = %.0f mm", r.aligned.s_mm[std::min(best, r.aligned.s_mm.size() - 1)]));
  }
  return out;
}

}  // namespace magnav::render
