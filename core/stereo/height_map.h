#pragma once
// Heights above the desk of what the left view sees, from dense stereo: the pair rectified and
// matched by a semi-global block matcher (camera/rectification.h) over a region of the left
// view, with the
// disparity search limited to the surfaces between min_height_m and max_height_m above the desk
// plane. Lines and corners tell where a book's borders may be; this tells which surface lies on
// which side of them: a top face is one level surface, and beyond a true border the surface
// drops to the desk or a side face (pipeline/level_surfaces.h, surfaceBeyond).
#include <vector>

#include <opencv2/core.hpp>

#include "camera/rectification.h"
#include "camera/stereo_calibration.h"
#include "stereo/book_stereo.h"

namespace rovis::stereo {

struct HeightMapOptions {
  bool enabled = true;
  int working_width_px = 512;   // the pair is matched this wide
  int block_px = 5;             // matching window (odd)
  double min_height_m = -0.03;  // surfaces searched: from a little below the desk ...
  double max_height_m = 0.25;   // ... to a stack of books
  // Disparities where the matching window's mean horizontal grey-level step (rectified left
  // image, per pixel) is below this are dropped: on a surface without texture the matcher only
  // carries the nearest edge's disparity across it. 0 = keep every match.
  double min_texture = 0.0;
  void check() const;           // throws rovis::Error(kBadArgument)
};

class HeightMap {
 public:
  // The desk plane's normal points to the camera's side (heights above it positive).
  // `left_region` (left pixels as delivered) is what is matched (grown to the rectified box
  // around it). Throws rovis::Error (kBadImage, kBadCalibration, kBadArgument) for input the
  // rectification refuses or a region outside the image.
  HeightMap(const cv::Mat& grey_L, const cv::Mat& grey_R, const camera::StereoCalibration& calib,
            const Plane& desk, const cv::Rect& left_region, const HeightMapOptions& options);

  // Heights above the desk (metres) at left-image pixels as delivered; NaN where nothing was
  // matched or the pixel lies outside the matched region.
  std::vector<float> heightsAt(const std::vector<cv::Point2d>& left_px) const;

  // Fraction of the matched region's pixels with a disparity (for diagnostics and tests).
  double matchedFraction() const;

  // How far from a border (delivered left pixels) the matching window reaches across it, with a
  // pixel of rectification to spare: a height closer to a border than this may be the other
  // side's.
  double windowReachPx() const { return (block_px_ / 2 + 2) / pair_.scale; }

 private:
  camera::StereoCalibration calib_;
  camera::RectifiedPair pair_;
  cv::Mat disparity_;  // CV_32F magnitudes, NaN: none
  cv::Rect region_;  // rectified left pixels matched
  Plane desk_;
  int block_px_ = 5;
};

}  // namespace rovis::stereo
