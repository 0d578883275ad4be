#include "render/run_frames.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"
#include "render/plot.hpp"

namespace magnav::render {

RunScene::RunScene(OffscreenGl& gl, const RunPlayback& run, const VideoOptions& o)
    : run_(run),
      scene_(gl, run.floor.pieces.empty() ? run.track : run.floor, run.magnetic_strip),
      w_(gl.width()),
      h_(gl.height()),
      view_(o.view),
      pitch_scale_(o.pitch_scale),
      top_(top_camera(run.floor.pieces.empty() ? run.track : run.floor, w_, h_)) {
  if (run.poses.empty() || run.sensor_mm.size() != run.poses.size() || run.t_s.size() != run.poses.size()) {
    throw std::runtime_error("the run has no pose to render");
  }
}

std::size_t RunScene::advance_to(double now) {
  while (row_ + 1 < run_.poses.size() && run_.t_s[row_ + 1] <= now) {
    ++row_;
    if (row_ % 4 == 0) trail_.push_back(run_.sensor_mm[row_]);
  }
  return row_;
}

cv::Mat RunScene::render() {
  RobotPose pose = run_.poses[row_];
  pose.pitch_rad *= pitch_scale_;
  const Camera cam = view_ == VideoView::chase    ? chase_camera(pose, w_, h_)
                     : view_ == VideoView::follow ? top_camera_at({pose.x_mm, pose.y_mm}, 900.0, w_, h_)
                                                  : top_;
  return scene_.render(cam, pose, run_.look, trail_);
}

RunHud::RunHud(const RunPlayback& run, int w, int h, double pitch_scale, std::shared_ptr<Font> font)
    : run_(run), w_(w), h_(h), pitch_scale_(pitch_scale), font_(std::move(font)) {
  inset_column_mm_ = std::max(1e-6, run.track.length_mm / std::max(1.0, inset_plot_frame().width));
}

void RunHud::catch_up(std::size_t row) {
  for (; taken_ < row; ++taken_) {
    const std::size_t i = taken_ + 1;
    add_inset_sample(i < run_.s_mm.size() ? run_.s_mm[i] : NAN, i < run_.error_mm.size() ? run_.error_mm[i] : NAN);
  }
  row_ = row;
}

// The error so far, for the inset, as a polyline draws it: per pixel column of the inset
// only the sample with the smallest and the one with the largest error, in their order (a
// run has ~10 samples a column; drawing all of them each frame was most of the HUD's time),
// and a gap where the sample is off the line.
void RunHud::add_inset_sample(double s, double e) {
  if (!std::isfinite(s) || !std::isfinite(e)) {
    close_inset_column();
    if (inset_e_.empty() || std::isfinite(inset_e_.back())) inset_s_.push_back(s), inset_e_.push_back(NAN);
    return;
  }
  inset_max_ = std::max(inset_max_, std::abs(e));
  const long column = std::lround(std::floor(s / inset_column_mm_));
  if (column != column_) close_inset_column(), column_ = column, lo_ = hi_ = {s, e};
  if (e < lo_[1]) lo_ = {s, e};
  if (e > hi_[1]) hi_ = {s, e};
}

void RunHud::close_inset_column() {
  if (column_ == kNoColumn) return;
  const bool low_first = lo_[0] <= hi_[0];
  for (const auto& p : {low_first ? lo_ : hi_, low_first ? hi_ : lo_})
    inset_s_.push_back(p[0]), inset_e_.push_back(p[1]);
  column_ = kNoColumn;
}

// The HUD's text size (px) for the frame, and the inset's box under the HUD's band.
double RunHud::hud_px() const { return static_cast<double>(h_) / 24.0 * std::min(1.0, 1.6 * w_ / h_ / (16.0 / 9.0)); }

cv::Rect2d RunHud::inset_box() const {
  const double px = hud_px();
  return {px * 0.4, px * 3.6, std::min(static_cast<double>(w_) * 0.48, px * 19), static_cast<double>(h_) * 0.24};
}

cv::Rect2d RunHud::inset_plot_frame() const {
  const cv::Rect2d box = inset_box();
  const double px = hud_px();
  return {box.x + px * 2.1, box.y + px * 0.5, box.width - px * 2.5, box.height - px * 1.7};
}

std::string hud_error_text(double error_mm, double s_mm, const Track& track) {
  if (std::isfinite(error_mm)) return format("error %+.1f mm", error_mm);
  if (!track.closed && s_mm >= track.length_mm - track.line_width_mm) return "past the end";
  return "off the line";
}

// The HUD, drawn with the same raster canvas as the figures.
void RunHud::draw(cv::Mat& frame, double now) const {
  if (frame.cols != w_ || frame.rows != h_) throw std::runtime_error("HUD drawn over a frame of another size");
  RasterCanvas raster(frame, font_);
  Canvas& hud = raster;
  const double px = hud_px();
  const double s = row_ < run_.s_mm.size() ? run_.s_mm[row_] : 0.0;
  const double w = static_cast<double>(w_), h = static_cast<double>(h_);
  hud.rect({0, 0, w, px * 3.2}, {255, 255, 255}, 0.75);
  const double err = row_ < run_.error_mm.size() ? run_.error_mm[row_] : 0.0;
  hud.text({px * 0.5, px * 1.25}, run_.name, px, palette::black, Align::left, false, true);
  hud.text({px * 0.5, px * 2.65}, format("t = %.2f s   ", now) + hud_error_text(err, s, run_.track), px, palette::black,
           Align::left);
  hud.text({w - px * 0.5, px * 2.65}, format("%.0f", s) + format(" / %.0f mm", run_.track.length_mm), px,
           palette::black, Align::right);
  const double frac = std::clamp(s / run_.track.length_mm, 0.0, 1.0);
  hud.rect({0, h - px * 0.5, w * frac, px * 0.5}, palette::blue);
  if (pitch_scale_ != 1.0) {
    hud.text({w - px * 0.5, h - px * 0.9}, format("pitch drawn x%g", pitch_scale_), px * 0.9, palette::black,
             Align::right);
  }
  draw_line_state(hud, px);
  if (!run_.error_mm.empty()) draw_error_inset(hud, px);
}

// What the firmware believes, at the band's top right: a coloured dot and its words.
void RunHud::draw_line_state(Canvas& hud, double px) const {
  const auto at = [&](const std::vector<double>& v) { return row_ < v.size() ? v[row_] : NAN; };
  const double lost = at(run_.line_lost), state = at(run_.line_state);
  if (!std::isfinite(lost) && !std::isfinite(state)) return;
  std::string words;
  Rgb color = palette::green;
  if (lost > 0.5) {
    words = "LINE LOST", color = palette::red;
  } else if (std::isfinite(state) && run_.magnetic_strip) {
    words = state > 0.5 ? "strip seen" : "no strip";
    if (state <= 0.5) color = palette::orange;
  } else if (std::isfinite(state)) {
    words = state > 0.5 ? "IR: line left" : state < -0.5 ? "IR: line right" : "IR: on the line";
    if (std::abs(state) > 0.5) color = palette::orange;
  } else {
    words = "line followed";
  }
  const double x = static_cast<double>(w_) - px * 0.5, y = px * 1.25, r = px * 0.35;
  hud.text({x, y}, words, px * 0.9, color, Align::right, false, true);
  const double dot_x = x - hud.text_width(words, px * 0.9, true) - px * 0.6;
  std::vector<cv::Point2d> dot;
  for (int i = 0; i < 20; ++i)
    dot.emplace_back(dot_x + r * std::cos(i * 0.314), y - px * 0.3 + r * std::sin(i * 0.314));
  hud.fill_polygon(dot, color);
}

// The lateral error against distance so far, under the HUD's band at the left (the robot
// is at the bottom of a chase view, the track ahead in the middle): the track's light
// zones and curves shaded as in Fig. 10, the axis growing with the largest error seen up
// to Fig. 10's 30 mm (a lost run's wandering is clipped at the edge).
void RunHud::draw_error_inset(Canvas& hud, double px) const {
  const cv::Rect2d box = inset_box();
  hud.rect(box, {255, 255, 255}, 0.78);
  PlotStyle st;
  st.font_px = px * 0.62, st.small_px = px * 0.55, st.line_px = std::max(1.2, px * 0.07), st.axis_px = 1.0;
  Plot p(hud, inset_plot_frame(), st);
  const double lim = std::clamp(std::ceil(inset_max_ * 1.2 / 5.0) * 5.0, 5.0, 30.0);
  p.set_limits(0, run_.track.length_mm, -lim, lim);
  for (const TrackRegion& r : run_.track.regions) {
    if (r.kind == RegionKind::light_zone) p.shade_x(r.s_start_mm, r.s_end_mm, {255, 214, 60}, 0.4);
    if (r.kind == RegionKind::curve) p.shade_x(r.s_start_mm, r.s_end_mm, palette::blue, 0.12);
  }
  p.set_y_ticks({-lim, 0.0, lim}, {format("%.0f", -lim), "0", format("%.0f", lim)});
  p.axes("distance (mm)", "");
  std::vector<double> s = inset_s_, e = inset_e_;
  if (column_ != kNoColumn) {  // the column the robot is in
    for (const auto& q : {lo_[0] <= hi_[0] ? lo_ : hi_, lo_[0] <= hi_[0] ? hi_ : lo_})
      s.push_back(q[0]), e.push_back(q[1]);
  }
  p.line(s, e, palette::red);
  p.finish();
}

}  // namespace magnav::render
