#include "render/figure_file.hpp"

#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.hpp"

namespace magnav::render {

void write_figure(const std::string& dir, const std::string& name, int w, int h, const std::shared_ptr<Font>& font,
                  const std::function<void(Canvas&)>& draw, const std::function<void(const std::string&)>& warn) {
  RasterCanvas raster(w, h, font);
  draw(raster);
  if (warn) {
    for (const std::string& issue : raster.layout_issues()) warn("layout: " + name + ": " + issue);
    for (const std::string& issue : raster.overlapping_texts()) warn("layout: " + name + ": " + issue);
  }
  std::vector<uchar> png;
  cv::imencode(".png", raster.mat(), png);
  write_file_atomically(dir + "/" + name + ".png", std::string(png.begin(), png.end()));
  SvgCanvas svg(w, h, font);
  draw(svg);
  write_file_atomically(dir + "/" + name + ".svg", svg.str());
}

}  // namespace magnav::render
