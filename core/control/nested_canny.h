#pragma once
// The Canny edge maps of one pair of derivatives for a whole ascending list of high thresholds
// T_H at once (low threshold T_L = low_ratio T_H, L2 magnitude): the same maps as cv::Canny on
// the derivatives (tested pixel for pixel), for the cost of about one Canny.
//
// Why it can be done: non-maximum suppression compares a pixel's gradient magnitude with its
// neighbours' and does not depend on the thresholds; a suppressed-maximum pixel is a candidate
// at T_H when its magnitude exceeds T_L, and an edge when its 8-connected component of
// candidates holds a pixel above T_H (the hysteresis). Both thresholds grow with T_H, so the
// edge maps are nested, and one union-find pass from the highest T_H down gives every pixel the
// highest T_H at which it is an edge (its level).
#include <vector>

#include <opencv2/core.hpp>

namespace rovis::control {

class NestedCanny {
 public:
  // dx, dy: CV_16SC1 of one size. mask: empty or CV_8U of that size; pixels where it is 0 are
  // never edges (cleared after the hysteresis, which may run through them, as surfaceEdges()
  // does). highs: the T_H values, ascending (duplicates allowed). Throws rovis::Error
  // (kBadArgument) on other types, sizes or an unsorted list.
  NestedCanny(const cv::Mat& dx, const cv::Mat& dy, const cv::Mat& mask, double low_ratio,
              const std::vector<int>& highs);

  size_t count() const { return start_.size() - 1; }
  cv::Size size() const { return size_; }
  // The edge map (CV_8U, 0 or 255) at highs[i], into *out (its buffer reused).
  void edges(size_t i, cv::Mat* out) const;
  // Edge pixels at highs[i] that are not edges at highs[i + 1] (offsets y * cols + x); for the
  // last i, the edges there. In ascending order of offset.
  const int* leavingBegin(size_t i) const { return order_.data() + start_[i]; }
  const int* leavingEnd(size_t i) const { return order_.data() + start_[i + 1]; }

 private:
  cv::Size size_;
  std::vector<int> order_;      // edge pixels by level, then by offset
  std::vector<size_t> start_;   // order_[start_[i] ..) are the edges at highs[i]
};

}  // namespace rovis::control
