#include "paper/part_labels.hpp"

#include <algorithm>
#include <cmath>

#include "render/plot.hpp"

namespace magnav::paper {

namespace {

// Baselines as near their anchors as a spacing of `gap` within [top, bottom] allows.
std::vector<double> spaced(const std::vector<double>& wanted, double gap, double top, double bottom) {
  std::vector<double> y = wanted;
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = std::max(y[i], i ? y[i - 1] + gap : top);
  for (std::size_t i = y.size(); i-- > 0;) y[i] = std::min(y[i], i + 1 < y.size() ? y[i + 1] - gap : bottom);
  return y;
}

void dot(render::Canvas& c, cv::Point2d p, double r, render::Rgb col) {
  std::vector<cv::Point2d> pts;
  for (int i = 0; i < 16; ++i) pts.push_back({p.x + r * std::cos(i * 0.3927), p.y + r * std::sin(i * 0.3927)});
  c.fill_polygon(pts, col);
}

}  // namespace

void draw_part_labels(render::Canvas& c, const std::vector<PartLabel>& labels, const LabelColumns& k) {
  const render::Rgb ink = render::palette::black;
  for (bool left : {true, false}) {
    std::vector<const PartLabel*> column;
    for (const PartLabel& l : labels)
      if ((l.anchor_px.x < k.split_x) == left) column.push_back(&l);
    std::sort(column.begin(), column.end(),
              [](const PartLabel* a, const PartLabel* b) { return a->anchor_px.y < b->anchor_px.y; });
    std::vector<double> wanted;
    for (const PartLabel* l : column) wanted.push_back(l->anchor_px.y + 0.35 * k.size_px);
    const std::vector<double> y = spaced(wanted, 1.45 * k.size_px, k.top, k.bottom);
    for (std::size_t i = 0; i < column.size(); ++i) {
      const double x = left ? k.left_x : k.right_x;
      c.text({x, y[i]}, column[i]->text, k.size_px, ink, left ? render::Align::right : render::Align::left);
      const cv::Point2d from{x + (left ? 8.0 : -8.0), y[i] - 0.35 * k.size_px};
      c.polyline({from, column[i]->anchor_px}, ink, 1.3);
      dot(c, column[i]->anchor_px, 3.5, ink);
    }
  }
}

}  // namespace magnav::paper
