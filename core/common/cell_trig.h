#pragma once
// cos and sin of a Hough maximum's angle. cv::HoughLines (and segmentation::HoughAccumulator) give
// angles at whole cells of 1 degree, as the cell index times the float step; their cos and sin
// are kept in a table computed once, with the very values std::cos and std::sin give for that
// angle. Any other angle is computed.
#include <array>
#include <cmath>

#include <opencv2/core.hpp>

namespace rovis {

inline void cellCosSin(float theta, double* c, double* s) {
  constexpr int kCells = 180;
  const float step = static_cast<float>(CV_PI / 180.0);
  static const std::array<std::array<double, 2>, kCells> table = [step] {
    std::array<std::array<double, 2>, kCells> t{};
    for (int k = 0; k < kCells; ++k) {
      const double a = static_cast<double>(static_cast<float>(k) * step);
      t[static_cast<size_t>(k)] = {std::cos(a), std::sin(a)};
    }
    return t;
  }();
  const int cell = cvRound(theta / step);
  if (cell >= 0 && cell < kCells && static_cast<float>(cell) * step == theta) {
    *c = table[static_cast<size_t>(cell)][0];
    *s = table[static_cast<size_t>(cell)][1];
  } else {
    *c = std::cos(static_cast<double>(theta));
    *s = std::sin(static_cast<double>(theta));
  }
}

}  // namespace rovis
