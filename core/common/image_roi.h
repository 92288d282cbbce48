#pragma once
// The image region the chain works on: a rectangle, optionally with a mask (same size as the
// rectangle, CV_8U, non-zero = inside) that cuts out the marker or follows the desk polygon.
#include <optional>

#include <opencv2/core.hpp>

namespace rovis {

struct ImageRoi {
  cv::Rect rect;  // in full-image pixels, inside the image
  cv::Mat mask;   // empty = the whole rectangle; else rect.size(), CV_8U
  // Homography from the desk plane (marker frame, metres) to the image, when the desk marker was
  // seen. Books lie flat, so their tops are parallel to the desk, and this homography maps any
  // such plane to the image up to a similarity: right angles and parallels measured through it
  // are true angles on the book, not perspective-distorted ones.
  std::optional<cv::Matx33d> image_from_desk;
  // The image's content area (roi/image_frame.h): smoothing does not reach across it. Empty =
  // the whole image.
  cv::Rect content;

  double area() const {
    return mask.empty() ? static_cast<double>(rect.area()) : cv::countNonZero(mask);
  }
  bool contains(const cv::Point2d& p) const {
    const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
    if (!rect.contains({x, y})) return false;
    return mask.empty() || mask.at<uchar>(y - rect.y, x - rect.x) != 0;
  }
};

}  // namespace rovis
