// A figure as files: NAME.png (raster) and NAME.svg (vector), the same drawing on each
// back-end, each file written atomically.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "render/canvas.hpp"

namespace magnav::render {

// `warn` hears each layout issue of the drawing (Canvas::layout_issues) as
// "layout: NAME: ...".
void write_figure(const std::string& dir, const std::string& name, int w, int h, const std::shared_ptr<Font>& font,
                  const std::function<void(Canvas&)>& draw, const std::function<void(const std::string&)>& warn = {});

}  // namespace magnav::render
