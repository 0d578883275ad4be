// Which figures of an analysed run `magnav analyze` draws (--figures, --figure): a plain
// request, without the renderer, so that the command line that builds it links none.
#pragma once

#include <string>
#include <vector>

namespace magnav::views {

// Every figure the logs allow (a figure a log cannot have is skipped and said so), or the
// ones named ("error-vs-distance", "overlay", "pitch"), each required.
struct FigureRequest {
  bool all = false;
  std::vector<std::string> names;
  bool any() const { return all || !names.empty(); }
};

}  // namespace magnav::views
