// Filmstrip frames of a run: the robot from above, centred on it, at the samples nearest
// to given arc lengths, each with its caption "t = ..., s = ...".
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "render/offscreen_gl.hpp"
#include "render/playback.hpp"

namespace magnav::render {

std::vector<std::pair<cv::Mat, std::string>> render_filmstrip(OffscreenGl& gl, const RunPlayback& run,
                                                              const std::vector<double>& s_mm, int frame_px);

}  // namespace magnav::render
