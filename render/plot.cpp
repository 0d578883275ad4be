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

Plot::Plot(Canvas& canvas, cv::Rect2d frame, PlotStyle style)
    : c_(canvas), frame_(frame), s_(style), layout_(frame, style.line_px) {}

Plot::~Plot() { finish(); }

void Plot::set_limits(double x0, double x1, double y0, double y1) { x0_ = x0, x1_ = x1, y0_ = y0, y1_ = y1; }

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
  // Ticks nice in the labels' unit, placed in the data's.
  const auto in_units = [](std::vector<double> t, double unit) {
    for (double& v : t) v *= unit;
    return t;
  };
  const auto xt = x_ticks_.empty()
                      ? in_units(nice_ticks(x0_ / x_unit_, x1_ / x_unit_,
                                            std::max(3, static_cast<int>(frame_.width / (5 * s_.font_px)))),
                                 x_unit_)
                      : x_ticks_;
  const auto yt = y_ticks_.empty() ? in_units(nice_ticks(y0_ / y_unit_, y1_ / y_unit_, 5), y_unit_) : y_ticks_;
  const double xs = xt.size() > 1 ? (xt[1] - xt[0]) / x_unit_ : 1, ys = yt.size() > 1 ? (yt[1] - yt[0]) / y_unit_ : 1;
  const double tick = s_.font_px * 0.3;
  const cv::Rect2d f = frame_;
  for (std::size_t i = 0; i < xt.size(); ++i) {
    const double x = px(xt[i]);
    const std::string label = x_labels_.empty() ? format_tick(xt[i] / x_unit_, xs) : x_labels_[i];
    record(Layer::grid, [=, this] { c_.polyline({{x, f.y}, {x, f.y + f.height}}, grid, s_.axis_px * 0.6); });
    record(Layer::frame, [=, this] {
      c_.polyline({{x, f.y + f.height}, {x, f.y + f.height + tick}}, palette::black, s_.axis_px);
      c_.text({x, f.y + f.height + tick + s_.small_px * 1.05}, label, s_.small_px, palette::black, Align::center);
    });
  }
  double widest = 0;
  for (std::size_t i = 0; i < yt.size(); ++i) {
    const double y = py(yt[i]);
    const std::string label = y_labels_.empty() ? format_tick(yt[i] / y_unit_, ys) : y_labels_[i];
    widest = std::max(widest, c_.text_width(label, s_.small_px));
    record(Layer::grid, [=, this] { c_.polyline({{f.x, y}, {f.x + f.width, y}}, grid, s_.axis_px * 0.6); });
    record(Layer::frame, [=, this] {
      c_.polyline({{f.x - tick, y}, {f.x, y}}, palette::black, s_.axis_px);
      c_.text({f.x - tick * 1.6, y + s_.small_px * 0.35}, label, s_.small_px, palette::black, Align::right);
    });
  }
  record(Layer::frame, [=, this] {
    c_.rect_outline(f, palette::black, s_.axis_px);
    if (!xlabel.empty()) {
      // Under the frame's middle, made smaller where the canvas is narrower than the label.
      const double size = c_.size_to_fit(xlabel, s_.font_px, c_.width() - s_.font_px);
      const cv::Point2d at{f.x + f.width / 2, f.y + f.height + tick + s_.small_px * 1.1 + s_.font_px * 1.25};
      c_.text(c_.anchor_inside(at, xlabel, size, Align::center), xlabel, size, palette::black, Align::center);
    }
    if (!ylabel.empty()) {
      const cv::Point2d at{f.x - tick * 2 - widest - s_.font_px * 0.45, f.y + f.height / 2};
      c_.text(c_.anchor_inside(at, ylabel, s_.font_px, Align::center, true), ylabel, s_.font_px, palette::black,
              Align::center, true);
    }
    if (!title.empty())
      c_.text({f.x, f.y - s_.font_px * 0.5}, title, s_.font_px, palette::black, Align::left, false, true);
  });
}

void Plot::line(const std::vector<double>& xs, const std::vector<double>& ys, Rgb c, const std::string& label,
                double width_scale, bool dashed) {
  // A gap (NaN) in the data is a gap in the line.
  std::vector<cv::Point2d> pts;
  auto flush = [&] {
    if (pts.size() > 1) {
      layout_.add_line(pts);
      record(Layer::data, [this, pts, c, w = s_.line_px * width_scale, dashed] { c_.polyline(pts, c, w, dashed); });
    }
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
  const cv::Rect2d r{px(x0), frame_.y, px(x1) - px(x0), frame_.height};
  record(Layer::shading, [this, r, c, alpha] { c_.rect(r, c, alpha); });
  if (!label.empty()) legend_.push_back({label, c, true});
}

void Plot::add_label_candidate(PendingLabel& l, cv::Point2d anchor, Align a) const {
  // The box of text on a baseline at `anchor`: DejaVu's ascent and descent of the size.
  const double w = c_.text_width(l.text, s_.small_px);
  const double x0 = a == Align::left ? anchor.x : a == Align::right ? anchor.x - w : anchor.x - w / 2;
  l.boxes.push_back({x0, anchor.y - s_.small_px * 0.8, x0 + w, anchor.y + s_.small_px * 0.25});
  l.anchors.push_back(anchor);
  l.aligns.push_back(a);
}

void Plot::vline(double x, Rgb c, const std::string& text, bool dashed, double text_row) {
  const double X = px(x);
  const cv::Rect2d f = frame_;
  record(Layer::reference, [=, this] { c_.polyline({{X, f.y}, {X, f.y + f.height}}, c, s_.axis_px, dashed); });
  if (text.empty()) return;
  // Along the top, right of the line then left of it, a line lower each time it is taken.
  PendingLabel l;
  l.text = text;
  l.color = c;
  const double gap = s_.small_px * 0.25;
  for (double row = text_row; row < text_row + 10; row += 1.0) {
    const double y = f.y + s_.small_px * (1.1 + 1.2 * row);
    add_label_candidate(l, {X + gap, y}, Align::left);
    add_label_candidate(l, {X - gap, y}, Align::right);
  }
  l.near_candidates = l.boxes.size();  // beside its line wherever it sits: no leader
  labels_.push_back(std::move(l));
}

void Plot::hline(double y, Rgb c, bool dashed) {
  const double Y = py(y);
  const cv::Rect2d f = frame_;
  record(Layer::reference, [=, this] { c_.polyline({{f.x, Y}, {f.x + f.width, Y}}, c, s_.axis_px, dashed); });
}

void Plot::marker(double x, double y, Rgb c, const std::string& text) {
  const double r = s_.line_px * 2.2;
  const cv::Point2d at{px(x), py(y)};
  std::vector<cv::Point2d> circle;
  for (int i = 0; i < 24; ++i) circle.emplace_back(at.x + r * std::cos(i * 0.2618), at.y + r * std::sin(i * 0.2618));
  layout_.add_obstacle({at.x - r, at.y - r, at.x + r, at.y + r});
  record(Layer::data, [this, circle, c] { c_.fill_polygon(circle, c); });
  if (text.empty()) return;
  // Beside the dot first (upper right, upper left, lower right, lower left), then farther
  // above and below it with a leader line back to the dot.
  PendingLabel l;
  l.text = text;
  l.color = c;
  const double dx = r * 1.6, up = r * 1.2, down = r * 1.2 + s_.small_px * 0.8, row = s_.small_px * 1.25;
  add_label_candidate(l, {at.x + dx, at.y - up}, Align::left);
  add_label_candidate(l, {at.x - dx, at.y - up}, Align::right);
  add_label_candidate(l, {at.x + dx, at.y + down}, Align::left);
  add_label_candidate(l, {at.x - dx, at.y + down}, Align::right);
  l.near_candidates = l.boxes.size();
  for (int k = 1; k <= 8; ++k) {
    for (Align a : {Align::left, Align::right}) {
      const double ax = a == Align::left ? at.x + dx : at.x - dx;
      add_label_candidate(l, {ax, at.y - up - k * row}, a);
      add_label_candidate(l, {ax, at.y + down + k * row}, a);
    }
  }
  l.has_leader = true;
  l.leader_from = at;
  labels_.push_back(std::move(l));
}

void Plot::label_near(cv::Point2d anchor, const std::string& text, Rgb c, Align a) {
  PendingLabel l;
  l.text = text;
  l.color = c;
  // Where asked, then in rings around it: half a line and more up and down, then sideways
  // by two thirds of the label's width.
  const double row = s_.small_px * 0.6, side = c_.text_width(text, s_.small_px) * 0.67;
  add_label_candidate(l, anchor, a);
  for (int k = 1; k <= 6; ++k) {
    for (double dy : {-k * row, k * row}) add_label_candidate(l, {anchor.x, anchor.y + dy}, a);
    for (double dx : {side, -side}) {
      for (double dy : {0.0, -k * row, k * row})
        add_label_candidate(l, {anchor.x + dx * (k <= 3 ? 1.0 : 1.5), anchor.y + dy}, a);
    }
  }
  labels_.push_back(std::move(l));
}

void Plot::draw_label(const PendingLabel& l) {
  bool clear = false;
  const std::size_t k = layout_.place(l.boxes, clear);
  if (!clear) c_.note_layout_issue("label '" + l.text + "' has no place clear of the data and the other labels");
  if (l.has_leader && k >= l.near_candidates) {
    // From the dot's edge to the box's nearer vertical edge, at the box's middle height.
    const LabelBox& b = l.boxes[k];
    const double to_x = l.leader_from.x < b.x0 ? b.x0 : b.x1, to_y = 0.5 * (b.y0 + b.y1);
    c_.polyline({l.leader_from, {to_x, to_y}}, {150, 150, 150}, s_.axis_px * 0.6);
  }
  c_.text(l.anchors[k], l.text, s_.small_px, l.color, l.aligns[k]);
}

void Plot::legend(Corner corner) {
  if (legend_.empty()) return;
  legend_corner_ = corner;
  want_legend_ = true;
}

void Plot::place_legend() {
  double w = 0;
  for (const Entry& e : legend_) w = std::max(w, c_.text_width(e.label, s_.small_px));
  const double row = s_.small_px * 1.35, swatch = s_.small_px * 1.6, pad = s_.small_px * 0.5;
  const double bw = w + swatch + 3 * pad, bh = row * static_cast<double>(legend_.size()) + pad;
  // The corner asked for, else the first other corner (then side) clear of the data, as
  // matplotlib's "best"; the legend then is an obstacle the labels keep off.
  std::vector<LabelBox> corners;
  std::vector<Corner> order = {legend_corner_};
  for (Corner c : {Corner::top_right, Corner::top_left, Corner::bottom_right, Corner::bottom_left}) {
    if (c != legend_corner_) order.push_back(c);
  }
  for (Corner c : order) {
    const bool right = c == Corner::top_right || c == Corner::bottom_right;
    const bool bottom = c == Corner::bottom_left || c == Corner::bottom_right;
    const double x = right ? frame_.x + frame_.width - bw - pad : frame_.x + pad;
    const double y = bottom ? frame_.y + frame_.height - bh - pad : frame_.y + pad;
    corners.push_back({x, y, x + bw, y + bh});
  }
  // And halfway up either side, where curves along the top and bottom leave room.
  const double mid_y = frame_.y + (frame_.height - bh) / 2;
  for (double x : {frame_.x + frame_.width - bw - pad, frame_.x + pad})
    corners.push_back({x, mid_y, x + bw, mid_y + bh});
  bool clear = false;
  const LabelBox box = corners[layout_.place(corners, clear)];
  if (!clear) c_.note_layout_issue("the legend covers the data wherever it goes");
  const double x = box.x0, y = box.y0;
  const std::vector<Entry> entries = legend_;
  record(Layer::legend, [=, this] {
    c_.rect({x, y, bw, bh}, {255, 255, 255}, 0.85);
    c_.rect_outline({x, y, bw, bh}, {190, 190, 190}, s_.axis_px * 0.6);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const double cy = y + pad + row * (static_cast<double>(i) + 0.5);
      if (entries[i].patch) {
        c_.rect({x + pad, cy - row * 0.3, swatch, row * 0.6}, entries[i].color, 0.35);
      } else {
        c_.polyline({{x + pad, cy}, {x + pad + swatch, cy}}, entries[i].color, s_.line_px);
      }
      c_.text({x + 2 * pad + swatch, cy + s_.small_px * 0.35}, entries[i].label, s_.small_px, palette::black,
              Align::left);
    }
  });
}

void Plot::draw_in(Layer layer, std::function<void(Canvas&)> draw) {
  record(layer, [this, draw = std::move(draw)] { draw(c_); });
}

void Plot::finish() {
  if (finished_) return;
  finished_ = true;
  if (want_legend_) place_legend();
  for (const PendingLabel& l : labels_) {
    record(Layer::labels, [this, &l] { draw_label(l); });
  }
  std::stable_sort(ops_.begin(), ops_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [layer, draw] : ops_) draw();
  ops_.clear();
}

}  // namespace magnav::render
