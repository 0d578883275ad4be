#include "render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace magnav::render {

PlotStyle PlotStyle::for_width(int px) {
  // At 300 dpi an 8 pt font is 33 px; scale with the figure so a double column reads alike.
  const double k = std::clamp(px / 1050.0, 0.6, 2.0);
  PlotStyle s;
  s.font_px = 31 * std::sqrt(k);
  s.small_px = 26 * std::sqrt(k);
  s.line_px = 3.0 * std::sqrt(k);
  s.axis_px = 2.0 * std::sqrt(k);
  return s;
}

std::string format_tick(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  std::string s = buf;
  if (!s.empty() && s[0] == '-') s = "\u2212" + s.substr(1);  // a true minus sign
  return s;
}

std::vector<double> Plot::nice_ticks(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  // The 1-2-5 step whose count of intervals is nearest the target.
  double step = mag, best = 1e18;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    const double miss = std::abs((hi - lo) / (m * mag) - target);
    if (miss < best) best = miss, step = m * mag;
  }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) t.push_back(v);
  return t;
}

Plot::Plot(Canvas& canvas, cv::Rect2d frame, PlotStyle style) : c_(canvas), frame_(frame), s_(style) {}

void Plot::set_limits(double x0, double x1, double y0, double y1) {
  x0_ = x0, x1_ = x1, y0_ = y0, y1_ = y1;
}

double Plot::px(double x) const { return frame_.x + (x - x0_) / (x1_ - x0_) * frame_.width; }
double Plot::py(double y) const { return frame_.y + frame_.height - (y - y0_) / (y1_ - y0_) * frame_.height; }

void Plot::set_y_ticks(const std::vector<double>& ticks, const std::vector<std::string>& labels) {
  y_ticks_ = ticks;
  y_labels_ = labels;
}

void Plot::set_x_ticks(const std::vector<double>& ticks, const std::vector<std::string>& labels) {
  x_ticks_ = ticks;
  x_labels_ = labels;
}

void Plot::axes(const std::string& xlabel, const std::string& ylabel, const std::string& title) {
  const Rgb grid{225, 225, 225};
  const auto xt = x_ticks_.empty() ? nice_ticks(x0_, x1_, std::max(3, static_cast<int>(frame_.width / (5 * s_.font_px))))
                                   : x_ticks_;
  const auto yt = y_ticks_.empty() ? nice_ticks(y0_, y1_, 5) : y_ticks_;
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  const double tick = s_.font_px * 0.3;
  for (std::size_t i = 0; i < xt.size(); ++i) {
    const double x = xt[i];
    c_.polyline({{px(x), frame_.y}, {px(x), frame_.y + frame_.height}}, grid, s_.axis_px * 0.6);
    c_.polyline({{px(x), frame_.y + frame_.height}, {px(x), frame_.y + frame_.height + tick}}, palette::black, s_.axis_px);
    c_.text({px(x), frame_.y + frame_.height + tick + s_.small_px * 1.05}, x_labels_.empty() ? format_tick(x, xs) : x_labels_[i],
            s_.small_px, palette::black, Align::center);
  }
  for (std::size_t i = 0; i < yt.size(); ++i) {
    const double y = yt[i];
    c_.polyline({{frame_.x, py(y)}, {frame_.x + frame_.width, py(y)}}, grid, s_.axis_px * 0.6);
    c_.polyline({{frame_.x - tick, py(y)}, {frame_.x, py(y)}}, palette::black, s_.axis_px);
    const std::string label = y_labels_.empty() ? format_tick(y, ys) : y_labels_[i];
    c_.text({frame_.x - tick * 1.6, py(y) + s_.small_px * 0.35}, label, s_.small_px, palette::black, Align::right);
  }
  c_.rect_outline(frame_, palette::black, s_.axis_px);
  if (!xlabel.empty()) {
    c_.text({frame_.x + frame_.width / 2, frame_.y + frame_.height + tick + s_.small_px * 1.1 + s_.font_px * 1.25}, xlabel,
            s_.font_px, palette::black, Align::center);
  }
  if (!ylabel.empty()) {
    double widest = 0;
    for (std::size_t i = 0; i < yt.size(); ++i) {
      widest = std::max(widest, c_.text_width(y_labels_.empty() ? format_tick(yt[i], ys) : y_labels_[i], s_.small_px));
    }
    c_.text({frame_.x - tick * 2 - widest - s_.font_px * 0.45, frame_.y + frame_.height / 2}, ylabel, s_.font_px,
            palette::black, Align::center, true);
  }
  if (!title.empty()) c_.text({frame_.x, frame_.y - s_.font_px * 0.5}, title, s_.font_px, palette::black, Align::left, false, true);
}

void Plot::line(const std::vector<double>& xs, const std::vector<double>& ys, Rgb c, const std::string& label,
                double width_scale, bool dashed) {
  // A gap (NaN) in the data is a gap in the line.
  std::vector<cv::Point2d> pts;
  auto flush = [&] {
    if (pts.size() > 1) c_.polyline(pts, c, s_.line_px * width_scale, dashed);
    pts.clear();
  };
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
      flush();
      continue;
    }
    const double y = std::clamp(ys[i], y0_ - (y1_ - y0_) * 0.02, y1_ + (y1_ - y0_) * 0.02);
    pts.emplace_back(px(xs[i]), py(y));
  }
  flush();
  if (!label.empty()) legend_.push_back({label, c, false});
}

void Plot::step(const std::vector<double>& xs, const std::vector<double>& ys, Rgb c, const std::string& label) {
  std::vector<double> sx, sy;
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
    if (i > 0) {
      sx.push_back(xs[i]);
      sy.push_back(ys[i - 1]);
    }
    sx.push_back(xs[i]);
    sy.push_back(ys[i]);
  }
  line(sx, sy, c, label);
}

void Plot::shade_x(double x0, double x1, Rgb c, double alpha, const std::string& label) {
  c_.rect({px(x0), frame_.y, px(x1) - px(x0), frame_.height}, c, alpha);
  if (!label.empty()) legend_.push_back({label, c, true});
}

void Plot::vline(double x, Rgb c, const std::string& text, bool dashed, double text_row) {
  c_.polyline({{px(x), frame_.y}, {px(x), frame_.y + frame_.height}}, c, s_.axis_px, dashed);
  if (!text.empty()) {
    // Right of the line, unless that runs past the frame: then left of it.
    const double y = frame_.y + s_.small_px * (1.1 + 1.2 * text_row), gap = s_.small_px * 0.25;
    const bool fits = px(x) + gap + c_.text_width(text, s_.small_px) <= frame_.x + frame_.width;
    c_.text({fits ? px(x) + gap : px(x) - gap, y}, text, s_.small_px, c, fits ? Align::left : Align::right);
  }
}

void Plot::hline(double y, Rgb c, bool dashed) {
  c_.polyline({{frame_.x, py(y)}, {frame_.x + frame_.width, py(y)}}, c, s_.axis_px, dashed);
}

void Plot::marker(double x, double y, Rgb c, const std::string& text) {
  const double r = s_.line_px * 2.2;
  std::vector<cv::Point2d> circle;
  for (int i = 0; i < 24; ++i) circle.emplace_back(px(x) + r * std::cos(i * 0.2618), py(y) + r * std::sin(i * 0.2618));
  c_.fill_polygon(circle, c);
  if (!text.empty()) c_.text({px(x) + r * 1.6, py(y) - r * 1.2}, text, s_.small_px, c, Align::left);
}

void Plot::legend(Corner corner) {
  const bool top_right = corner == Corner::top_right || corner == Corner::bottom_right;
  const bool bottom = corner == Corner::bottom_left || corner == Corner::bottom_right;
  if (legend_.empty()) return;
  double w = 0;
  for (const Entry& e : legend_) w = std::max(w, c_.text_width(e.label, s_.small_px));
  const double row = s_.small_px * 1.35, swatch = s_.small_px * 1.6, pad = s_.small_px * 0.5;
  const double bw = w + swatch + 3 * pad, bh = row * static_cast<double>(legend_.size()) + pad;
  const double x = top_right ? frame_.x + frame_.width - bw - pad : frame_.x + pad;
  const double y = bottom ? frame_.y + frame_.height - bh - pad : frame_.y + pad;
  c_.rect({x, y, bw, bh}, {255, 255, 255}, 0.85);
  c_.rect_outline({x, y, bw, bh}, {190, 190, 190}, s_.axis_px * 0.6);
  for (std::size_t i = 0; i < legend_.size(); ++i) {
    const double cy = y + pad + row * (static_cast<double>(i) + 0.5);
    if (legend_[i].patch) {
      c_.rect({x + pad, cy - row * 0.3, swatch, row * 0.6}, legend_[i].color, 0.35);
    } else {
      c_.polyline({{x + pad, cy}, {x + pad + swatch, cy}}, legend_[i].color, s_.line_px);
    }
    c_.text({x + 2 * pad + swatch, cy + s_.small_px * 0.35}, legend_[i].label, s_.small_px, palette::black, Align::left);
  }
}

}  // namespace magnav::render
