#pragma once
// A stereo pair rectified for dense matching: both views undistorted, rotated so that epipolar
// lines run along rows (OpenCV's stereoRectify on P_L, P_R decomposed), scaled to a working
// width, and a semi-global block matcher's disparities on it. Used for the desk measured in
// stereo (roi/stereo_desk.h) and for the heights of the desk's surfaces (stereo/height_map.h).
#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"

namespace rovis::camera {

struct RectifiedPair {
  cv::Mat left, right;     // rectified grey images (CV_8UC1)
  cv::Size size;
  double scale = 1;        // working pixels per delivered pixel (the scaling before rectifying)
  double fb = 0;           // focal length x baseline (rectified pixels x metres): depth = fb / |d|
  // Right camera to the left of the left one: the matched disparities are negative.
  bool negative = false;
  cv::Matx33d ideal_to_rect;  // ideal left pixel of P_L (delivered size) -> rectified left pixel
  cv::Matx33d rect_inv;        // P1^-1: rectified left pixel (x, y, 1) -> ray at depth 1 in
                               // the rectified left camera
  cv::Matx33d rect_to_left;    // rotation of that camera's frame into the left camera's (R1^T)
  cv::Matx33d left_to_world;   // and of the left camera's into the world's
  cv::Vec3d centre_L;          // left camera centre, world

  // World direction of the ray through rectified left pixel (x, y), at depth 1.
  cv::Vec3d ray(double x, double y) const {
    return left_to_world * (rect_to_left * (rect_inv * cv::Vec3d(x, y, 1.0)));
  }
  // The world point seen at rectified left pixel (x, y) with disparity magnitude |d| > 0.
  cv::Vec3d world(double x, double y, double abs_disparity) const {
    cv::Vec3d r = rect_inv * cv::Vec3d(x, y, 1.0);
    r *= 1.0 / r[2];
    return centre_L + left_to_world * (rect_to_left * (r * (fb / abs_disparity)));
  }
  // Disparity magnitude at rectified left pixel (x, y) of the plane n . X = d (world), or a
  // negative number when the pixel's ray does not meet it in front of the camera.
  double planeDisparity(double x, double y, const cv::Vec3d& n, double d) const;
};

// Throws rovis::Error: kBadImage for images that are not two 8-bit grey images of the
// calibration's size, kBadCalibration for cameras that are not side by side (rectified epipolar
// lines would not run along rows).
RectifiedPair rectifyPair(const cv::Mat& grey_L, const cv::Mat& grey_R,
                          const StereoCalibration& calib, int working_width_px);

// Disparity magnitudes (CV_32F, pair.size, NaN where nothing matched) of OpenCV's semi-global
// block matcher (3-way, smoothness 8 and 32 times block^2, uniqueness 10 %, speckle filter) over
// `region` of the rectified left image (NaN elsewhere; empty: all of it), searched for
// magnitudes in [min_abs_px, max_abs_px]. The right image is taken from as far beyond the
// region as the search reaches, padded where that leaves the image, so that the region's first
// columns match too.
cv::Mat semiGlobalDisparities(const RectifiedPair& pair, double min_abs_px, double max_abs_px,
                              int block_px, cv::Rect region = {});

}  // namespace rovis::camera
