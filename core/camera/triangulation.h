#pragma once
// Linear stereo triangulation (the paper's Eq. 7-8, Hartley & Zisserman's DLT): p x (P X) = 0 for
// both views stacked into A X = 0, solved by SVD as the right singular vector of the smallest
// singular value, then dehomogenised.
#include <opencv2/core.hpp>

namespace rovis::camera {

struct Triangulated {
  cv::Vec3d X;            // world point, metres
  double reprojection_px; // RMS reprojection error over both views
  bool in_front;          // positive depth in both cameras
};

// Pixels are ideal (undistorted) pixels of P_L and P_R.
Triangulated triangulate(const cv::Matx34d& P_L, const cv::Matx34d& P_R, const cv::Point2d& x_L,
                         const cv::Point2d& x_R);

// Depth of X along the optical axis of P (positive in front of the camera).
double depth(const cv::Matx34d& P, const cv::Vec3d& X);

}  // namespace rovis::camera
