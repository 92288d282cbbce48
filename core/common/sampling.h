#pragma once
// Bilinear sampling of 8-bit images, one channel at a time (grey or BGR).
#include <cmath>

#include <opencv2/core.hpp>

namespace rovis {

// NaN outside the image (the 2x2 neighbourhood must be inside).
inline double bilinear(const cv::Mat& img, int channel, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= img.cols || y0 + 1 >= img.rows) return NAN;
  const int cn = img.channels();
  const double fx = x - x0, fy = y - y0;
  const uchar* r0 = img.ptr<uchar>(y0) + x0 * cn + channel;
  const uchar* r1 = img.ptr<uchar>(y0 + 1) + x0 * cn + channel;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[cn]) + fy * ((1 - fx) * r1[0] + fx * r1[cn]);
}

// Largest absolute channel difference between two points: the contrast of a colour edge.
inline double maxChannelDifference(const cv::Mat& img, const cv::Point2d& a, const cv::Point2d& b) {
  double best = NAN;
  for (int c = 0; c < img.channels(); ++c) {
    const double d = bilinear(img, c, a.x, a.y) - bilinear(img, c, b.x, b.y);
    if (std::isfinite(d) && !(std::abs(d) <= std::abs(best))) best = d;
  }
  return best;
}

}  // namespace rovis
