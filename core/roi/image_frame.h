#pragma once
// The part of an image that holds the scene. Real cameras and their drivers often deliver a black
// frame: rows or columns at the image's edge left dark by the sensor's readout, by letter-boxing
// or by stereo rectification. Its inner border is a straight, strong edge along the image's
// sides, and four of them are a perfect "book" as large as the image. The chain works inside the
// content area instead, and does not smooth across its border either.
#include <opencv2/core.hpp>

namespace rovis::roi {

struct FrameOptions {
  bool enabled = true;
  // A row (column) at the edge is frame when at least min_dark_fraction of its pixels are at or
  // below the frame level: min(max_level, level_of_median * median grey of the image). The level
  // follows the image's median so that a dark scene (15 lx) is not taken for a frame.
  double max_level = 20;
  double level_of_median = 0.25;
  double min_dark_fraction = 0.9;
  double max_fraction = 0.1;  // at most this fraction of the width (height) per side
  int blend_px = 2;           // trimmed beyond the last frame row: the blend into the scene

  void check() const;  // throws rovis::Error(kBadArgument)
};

// The image rectangle without its dark frame (the whole image when there is none). grey: 8-bit,
// one channel, not empty.
cv::Rect contentArea(const cv::Mat& grey, const FrameOptions& o = {});

}  // namespace rovis::roi
