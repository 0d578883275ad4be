// Reading a written video back, as a player would (the render and views tests).
#pragma once

#include <string>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

namespace magnav::test {

// The frames OpenCV decodes from `path`, each checked to be width x height.
inline int count_video_frames(const std::string& path, int width, int height) {
  cv::VideoCapture cap(path);
  int n = 0;
  for (cv::Mat m; cap.read(m); ++n) {
    EXPECT_EQ(m.cols, width);
    EXPECT_EQ(m.rows, height);
  }
  return n;
}

}  // namespace magnav::test
