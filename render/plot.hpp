// A small plotting layer over Canvas: a rectangular frame mapping data to pixels, nice
// ticks, axis labels, lines, steps, shaded spans, reference lines, annotations, a legend.
// Sizes are in pixels of the output; PlotStyle::for_width picks print sizes for a figure
// of that many pixels at 300 dpi.
// Calls record; finish() (or the destructor) draws, layer by layer whatever the order of
// the calls: shading, grid, reference lines, data, the frame and its ticks, labels, the
// legend. Labels are placed last, each at the first of its candidate places clear of the
// data, the other labels and the legend (label_layout.hpp); one with no clear place is
// noted on the canvas (Canvas::layout_issues).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "render/canvas.hpp"
#include "render/label_layout.hpp"

namespace magnav::render {

struct PlotStyle {
  double font_px = 30, small_px = 25, line_px = 3, axis_px = 2;
  static PlotStyle for_width(int px);
};

namespace palette {
inline constexpr Rgb blue{31, 119, 180}, orange{255, 127, 14}, green{44, 160, 44}, red{214, 39, 40},
    purple{148, 103, 189}, brown{140, 86, 75}, grey{127, 127, 127}, black{20, 20, 20}, light{235, 235, 235};
// The colour cycle, as matplotlib's C0, C1, ...: blue, orange, green, red, purple, brown.
inline Rgb cycle(int i) {
  constexpr Rgb colors[] = {blue, orange, green, red, purple, brown};
  return colors[((i % 6) + 6) % 6];
}
}  // namespace palette

enum class Corner { top_right, top_left, bottom_right, bottom_left };

enum class Layer { shading, grid, reference, data, frame, labels, legend };

class Plot {
 public:
  Plot(Canvas& canvas, cv::Rect2d frame, PlotStyle style);
  ~Plot();
  Plot(const Plot&) = delete;
  Plot& operator=(const Plot&) = delete;
  // Draws what was recorded; later calls record nothing more.
  void finish();
  void set_limits(double x0, double x1, double y0, double y1);
  double px(double x) const;
  double py(double y) const;
  const cv::Rect2d& frame() const { return frame_; }

  void axes(const std::string& xlabel, const std::string& ylabel, const std::string& title = "");
  void line(const std::vector<double>& xs, const std::vector<double>& ys, Rgb c, const std::string& label = "",
            double width_scale = 1.0, bool dashed = false);
  void step(const std::vector<double>& xs, const std::vector<double>& ys, Rgb c, const std::string& label = "");
  void shade_x(double x0, double x1, Rgb c, double alpha, const std::string& label = "");
  // The label goes at the top, right of the line (else left), `text_row` lines down at
  // first, lower where that is taken.
  void vline(double x, Rgb c, const std::string& text = "", bool dashed = true, double text_row = 0);
  void hline(double y, Rgb c, bool dashed = true);
  void marker(double x, double y, Rgb c, const std::string& text = "");
  // A label written at a pixel anchor (on its baseline), or as near it as is clear of the
  // data and the other labels.
  void label_near(cv::Point2d anchor, const std::string& text, Rgb c, Align a = Align::left);
  // In `corner`, or the first other corner (then halfway up a side) clear of the data.
  void legend(Corner corner = Corner::top_right);
  // A drawing of the caller's, in pixels (px/py), drawn in `layer` among the plot's own.
  void draw_in(Layer layer, std::function<void(Canvas&)> draw);
  // A data line drawn that way (or by hand): the labels keep clear of it too.
  void note_data_line(const std::vector<cv::Point2d>& pts) { layout_.add_line(pts); }
  // The axes' tick labels in another unit than the data: a tick's label is its value divided
  // by the unit (1000 for data in mm labelled in m), the ticks nice in that unit.
  void set_tick_units(double x_unit, double y_unit) { x_unit_ = x_unit, y_unit_ = y_unit; }
  void set_y_ticks(const std::vector<double>& ticks, const std::vector<std::string>& labels);
  // Explicit x ticks (e.g. decades on a log10 axis).
  void set_x_ticks(const std::vector<double>& ticks, const std::vector<std::string>& labels);

  // "Nice" tick positions covering [lo, hi] with about `target` steps of 1, 2 or 5 x 10^k.
  static std::vector<double> nice_ticks(double lo, double hi, int target = 5);

 private:
  struct Entry {
    std::string label;
    Rgb color;
    bool patch;
  };
  // A label's candidate places, in order of preference; `leader_from` draws a thin line
  // from a marker to a label placed away from it.
  struct PendingLabel {
    std::string text;
    Rgb color{};
    std::vector<LabelBox> boxes;
    std::vector<cv::Point2d> anchors;
    std::vector<Align> aligns;
    bool has_leader = false;
    cv::Point2d leader_from;
    std::size_t near_candidates = 1;  // candidates this close need no leader
  };
  void record(Layer layer, std::function<void()> draw) { ops_.emplace_back(layer, std::move(draw)); }
  void add_label_candidate(PendingLabel& l, cv::Point2d anchor, Align a) const;
  void draw_label(const PendingLabel& l);
  void place_legend();
  Canvas& c_;
  cv::Rect2d frame_;
  PlotStyle s_;
  std::vector<std::pair<Layer, std::function<void()>>> ops_;
  std::vector<PendingLabel> labels_;
  LabelLayout layout_;
  bool finished_ = false;
  bool want_legend_ = false;
  Corner legend_corner_ = Corner::top_right;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
  double x_unit_ = 1, y_unit_ = 1;
  std::vector<Entry> legend_;
  std::vector<double> y_ticks_, x_ticks_;
  std::vector<std::string> y_labels_, x_labels_;
};

std::string format_tick(double v, double step);

}  // namespace magnav::render
