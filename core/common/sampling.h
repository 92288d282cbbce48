#pragma once
// Bilinear sampling of 8-bit images (grey or BGR): one channel, or all of them at one point.
#include <cmath>

#include <opencv2/core.hpp>

namespace rovis {

// The 2x2 neighbourhood of (x, y) and its weights, for every channel at once; r0 null outside
// the image (the neighbourhood must be inside).
struct BilinearSample {
  const uchar* r0 = nullptr;  // pixel (x0, y0), first channel
  const uchar* r1 = nullptr;  // pixel (x0, y0 + 1)
  double fx = 0, fy = 0;
  int cn = 1;
  double at(int c) const {
    return (1 - fy) * ((1 - fx) * r0[c] + fx * r0[c + cn]) + fy * ((1 - fx) * r1[c] + fx * r1[c + cn]);
  }
};

inline BilinearSample bilinearSample(const cv::Mat& img, double x, double y) {
  BilinearSample p;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= img.cols || y0 + 1 >= img.rows) return p;
  p.cn = img.channels();
  p.fx = x - x0;
  p.fy = y - y0;
  p.r0 = img.ptr<uchar>(y0) + x0 * p.cn;
  p.r1 = img.ptr<uchar>(y0 + 1) + x0 * p.cn;
  return p;
}

// NaN outside the image (the 2x2 neighbourhood must be inside).
inline double bilinear(const cv::Mat& img, int channel, double x, double y) {
  const BilinearSample p = bilinearSample(img, x, y);
  return p.r0 ? p.at(channel) : NAN;
}

// Largest absolute channel difference between two points: the contrast of a colour edge.
inline double maxChannelDifference(const cv::Mat& img, const cv::Point2d& a, const cv::Point2d& b) {
  const BilinearSample pa = bilinearSample(img, a.x, a.y), pb = bilinearSample(img, b.x, b.y);
  if (!pa.r0 || !pb.r0) return NAN;
  double best = NAN;
  for (int c = 0; c < pa.cn; ++c) {
    const double d = pa.at(c) - pb.at(c);
    if (!(std::abs(d) <= std::abs(best))) best = d;
  }
  return best;
}

}  // namespace rovis
