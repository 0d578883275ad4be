// Where a text label may go: the first of its candidate boxes that covers no data line, no
// other label and nothing else already claimed, inside the plot's frame. A figure's
// annotations are placed after its data is known, so no label is written across a curve.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace magnav::render {

struct LabelBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels, y down
  bool overlaps(const LabelBox& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool inside(const cv::Rect2d& r) const {
    return x0 >= r.x && y0 >= r.y && x1 <= r.x + r.width && y1 <= r.y + r.height;
  }
  LabelBox grown(double by) const { return {x0 - by, y0 - by, x1 + by, y1 + by}; }
};

// Whether the segment a-b passes through the box (Liang-Barsky clipping).
bool segment_crosses_box(cv::Point2d a, cv::Point2d b, const LabelBox& box);

class LabelLayout {
 public:
  // Labels must lie inside `frame`; `margin_px` is the clearance kept from data lines.
  LabelLayout(cv::Rect2d frame, double margin_px) : frame_(frame), margin_(margin_px) {}
  void add_line(const std::vector<cv::Point2d>& pts);
  void add_obstacle(const LabelBox& box) { claimed_.push_back(box); }

  // The first candidate that is clear, claimed for it; when none is, the one covering the
  // fewest obstacles, and `clear` false.
  std::size_t place(const std::vector<LabelBox>& candidates, bool& clear);
  // How many data segments and claimed boxes `box` covers, and whether it leaves the frame.
  int conflicts(const LabelBox& box) const;

 private:
  struct Line {
    std::vector<cv::Point2d> pts;
    LabelBox bounds;
  };
  cv::Rect2d frame_;
  double margin_;
  std::vector<Line> lines_;
  std::vector<LabelBox> claimed_;
};

}  // namespace magnav::render
