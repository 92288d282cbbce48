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
  // bilinear() per channel, with the two points' neighbourhoods and weights found once.
  const int ax = static_cast<int>(std::floor(a.x)), ay = static_cast<int>(std::floor(a.y));
  const int bx = static_cast<int>(std::floor(b.x)), by = static_cast<int>(std::floor(b.y));
  if (ax < 0 || ay < 0 || ax + 1 >= img.cols || ay + 1 >= img.rows || bx < 0 || by < 0 ||
      bx + 1 >= img.cols || by + 1 >= img.rows)
    return NAN;
  const int cn = img.channels();
  const double afx = a.x - ax, afy = a.y - ay, bfx = b.x - bx, bfy = b.y - by;
  const uchar* a0 = img.ptr<uchar>(ay) + ax * cn;
  const uchar* a1 = img.ptr<uchar>(ay + 1) + ax * cn;
  const uchar* b0 = img.ptr<uchar>(by) + bx * cn;
  const uchar* b1 = img.ptr<uchar>(by + 1) + bx * cn;
  double best = NAN;
  for (int c = 0; c < cn; ++c) {
    const double va = (1 - afy) * ((1 - afx) * a0[c] + afx * a0[c + cn]) +
                      afy * ((1 - afx) * a1[c] + afx * a1[c + cn]);
    const double vb = (1 - bfy) * ((1 - bfx) * b0[c] + bfx * b0[c + cn]) +
                      bfy * ((1 - bfx) * b1[c] + bfx * b1[c + cn]);
    const double d = va - vb;
    if (!(std::abs(d) <= std::abs(best))) best = d;
  }
  return best;
}

}  // namespace rovis
