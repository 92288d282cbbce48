#pragma once
// The standard Hough transform's accumulator as cv::HoughLines (rho 1 px, theta 1 degree) builds
// it, kept between calls so that edge pixels can be added and removed: the votes for a fixed
// edge set do not depend on T_HG, and the Canny edge sets of neighbouring T_H differ by few
// pixels. maxima() returns exactly the lines cv::HoughLines(edges, lines, 1, CV_PI / 180, t)
// returns for every t at once (same quantisation, same local-maximum rule; tested). The chain's
// segmentation uses it in place of cv::HoughLines (its votes four angles at a time).
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace rovis::segmentation {

class HoughAccumulator {
 public:
  explicit HoughAccumulator(cv::Size image);

  // Adds (+1) or removes (-1) the votes of edge pixel (x, y).
  void vote(int x, int y, int sign);
  // Applies the difference between two edge maps of the image size (CV_8U, non-zero = edge).
  void update(const cv::Mat& old_edges, const cv::Mat& new_edges);
  // Adds the votes of every edge pixel of an edge map of the image size (CV_8U, non-zero = edge).
  void add(const cv::Mat& edges);
  void clear();

  // All local maxima with more than min_votes votes as (rho, theta, votes), strongest first
  // (ties in cv::HoughLines' order); only the first max_count of them.
  std::vector<cv::Vec3f> maxima(int min_votes, size_t max_count = SIZE_MAX) const;

  int numAngle() const { return num_angle_; }
  int numRho() const { return num_rho_; }

 private:
  cv::Size size_;
  int num_angle_ = 0, num_rho_ = 0;
  float theta_ = 0;
  std::vector<float> sin_, cos_;
  std::vector<int> row_base_;
  std::vector<int> accum_;  // (num_angle + 2) x (num_rho + 2), as OpenCV lays it out
};

}  // namespace rovis::segmentation
