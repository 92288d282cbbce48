#pragma once
// Exact synthetic test images: filled convex quads rendered with 8x supersampling and area
// averaging, so edge positions are known to a small fraction of a pixel.
#include <vector>

#include <opencv2/imgproc.hpp>

#include "common/quad.h"

namespace rovis::test {

struct FilledQuad {
  Quad corners;
  double value;
};

inline cv::Mat renderQuads(cv::Size size, double background, const std::vector<FilledQuad>& quads,
                           int ss = 8) {
  cv::Mat big(size.height * ss, size.width * ss, CV_8U, cv::Scalar(background));
  for (const auto& q : quads) {
    std::vector<cv::Point> pts;
    // Pixel centres at integer coordinates: supersampled pixel k covers [k/ss - 0.5, ...).
    for (const auto& p : q.corners)
      pts.emplace_back(cv::Point(static_cast<int>(std::lround(((p.x + 0.5) * ss - 0.5) * 16)),
                                 static_cast<int>(std::lround(((p.y + 0.5) * ss - 0.5) * 16))));
    cv::fillConvexPoly(big, pts, cv::Scalar(q.value), cv::LINE_8, 4);
  }
  cv::Mat out;
  cv::resize(big, out, size, 0, 0, cv::INTER_AREA);
  return out;
}

inline Quad rotatedRect(cv::Point2d c, double w, double h, double deg) {
  const double a = deg * CV_PI / 180, ca = std::cos(a), sa = std::sin(a);
  Quad q;
  const double u[4] = {-w / 2, w / 2, w / 2, -w / 2}, v[4] = {-h / 2, -h / 2, h / 2, h / 2};
  for (int i = 0; i < 4; ++i) q[i] = c + cv::Point2d(ca * u[i] - sa * v[i], sa * u[i] + ca * v[i]);
  return orderTopLeftClockwise(q);
}

}  // namespace rovis::test
