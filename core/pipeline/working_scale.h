#pragma once
// The chain's working resolution. Every pixel parameter of the chain (line lengths, gaps,
// support tolerances, corner reach, T_HG itself: votes are edge pixels) was chosen for images
// 1024 pixels wide, the paper's Bumblebee-class camera. A camera with another sensor is not
// another scene: images are resampled to the working width before the chain runs, and every
// result is mapped back to the delivered pixels. The calibration follows exactly: resampling
// is the affine map A(x) = (s_x (x + 0.5) - 0.5, s_y (y + 0.5) - 0.5) of cv::resize, so
// P' = A P and K' = A K (the distortion coefficients act on normalised coordinates and stay).
#include <optional>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"
#include "common/image_roi.h"
#include "common/quad.h"
#include "segmentation/boundary_segmentation.h"

namespace rovis::pipeline {

struct ViewResult;
struct StereoResult;

class WorkingScale {
 public:
  // working_width 0: the delivered resolution is the working one. Otherwise the image is
  // resampled to that width, the height in proportion (at least 1 pixel).
  WorkingScale(cv::Size delivered, int working_width);

  bool identity() const { return identity_; }
  cv::Size delivered() const { return delivered_; }
  cv::Size working() const { return working_; }
  double sx() const { return sx_; }
  double sy() const { return sy_; }

  // Delivered -> working.
  cv::Mat image(const cv::Mat& delivered) const;  // INTER_AREA down, INTER_LINEAR up
  cv::Point2d toWorking(const cv::Point2d& p) const;
  cv::Rect toWorking(const cv::Rect& r) const;    // the working pixels the rectangle covers
  ImageRoi toWorking(const ImageRoi& roi) const;
  camera::StereoCalibration toWorking(const camera::StereoCalibration& c) const;

  // Working -> delivered.
  cv::Point2d toDelivered(const cv::Point2d& p) const;
  Quad toDelivered(const Quad& q) const;
  cv::Rect toDelivered(const cv::Rect& r) const;
  ImageRoi toDelivered(const ImageRoi& roi) const;
  segmentation::Line toDelivered(const segmentation::Line& l) const;
  // Every geometric item of a result. Of the segmentation's images only the edge map is kept
  // (resampled into the delivered ROI, for display); the smoothed image and the derivatives
  // exist at the working resolution only and are released.
  void toDelivered(ViewResult* v) const;
  void toDelivered(StereoResult* r) const;

 private:
  cv::Size delivered_, working_;
  double sx_ = 1, sy_ = 1;
  bool identity_ = true;
  cv::Matx33d A_, A_inv_;  // delivered -> working pixels and back
};

}  // namespace rovis::pipeline
