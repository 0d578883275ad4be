// Labels with leader lines for the parts of a drawing: two columns, one either side of the
// drawing, each label level with its part as far as the column's spacing allows.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "render/canvas.hpp"

namespace magnav::paper {

struct PartLabel {
  cv::Point2d anchor_px;  // the point on the part the leader ends at
  std::string text;
};

struct LabelColumns {
  double left_x = 0, right_x = 0;  // the left column's text ends here; the right one's starts here
  double split_x = 0;              // anchors left of this are labelled in the left column
  double top = 0, bottom = 0;      // the baselines' range
  double size_px = 20;
};

void draw_part_labels(render::Canvas& c, const std::vector<PartLabel>& labels, const LabelColumns& cols);

}  // namespace magnav::paper
