#include "render/label_layout.hpp"

#include <algorithm>
#include <limits>

namespace magnav::render {

bool segment_crosses_box(cv::Point2d a, cv::Point2d b, const LabelBox& box) {
  // Clip the parameter t of a + t (b - a) to each slab of the box; it crosses when an
  // interval of t in [0, 1] survives all four.
  double t0 = 0.0, t1 = 1.0;
  const double d[2] = {b.x - a.x, b.y - a.y};
  const double lo[2] = {box.x0 - a.x, box.y0 - a.y}, hi[2] = {box.x1 - a.x, box.y1 - a.y};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (lo[k] > 0.0 || hi[k] < 0.0) return false;  // parallel and outside the slab
      continue;
    }
    double ta = lo[k] / d[k], tb = hi[k] / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

void LabelLayout::add_line(const std::vector<cv::Point2d>& pts) {
  if (pts.empty()) return;
  Line l{pts, {pts[0].x, pts[0].y, pts[0].x, pts[0].y}};
  for (const cv::Point2d& p : pts) {
    l.bounds.x0 = std::min(l.bounds.x0, p.x), l.bounds.x1 = std::max(l.bounds.x1, p.x);
    l.bounds.y0 = std::min(l.bounds.y0, p.y), l.bounds.y1 = std::max(l.bounds.y1, p.y);
  }
  lines_.push_back(std::move(l));
}

int LabelLayout::conflicts(const LabelBox& box) const {
  int n = box.inside(frame_) ? 0 : 1;
  const LabelBox near = box.grown(margin_);
  for (const LabelBox& c : claimed_) n += near.overlaps(c);
  for (const Line& l : lines_) {
    if (!near.overlaps(l.bounds.grown(1.0))) continue;
    if (l.pts.size() == 1) {
      n += near.overlaps({l.pts[0].x, l.pts[0].y, l.pts[0].x, l.pts[0].y});
      continue;
    }
    for (std::size_t i = 1; i < l.pts.size(); ++i) n += segment_crosses_box(l.pts[i - 1], l.pts[i], near);
  }
  return n;
}

std::size_t LabelLayout::place(const std::vector<LabelBox>& candidates, bool& clear) {
  std::size_t best = 0;
  int fewest = std::numeric_limits<int>::max();
  for (std::size_t i = 0; i < candidates.size() && fewest > 0; ++i) {
    const int n = conflicts(candidates[i]);
    if (n < fewest) fewest = n, best = i;
  }
  clear = fewest == 0;
  if (!candidates.empty()) claimed_.push_back(candidates[best]);
  return best;
}

}  // namespace magnav::render
