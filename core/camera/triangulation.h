#pragma once
// Linear stereo triangulation (the paper's Eq. 7-8, Hartley & Zisserman's DLT): p x (P X) = 0 for
// both views stacked into A X = 0, solved by SVD as the right singular vector of the smallest
// singular value, then dehomogenised.
#include <cstring>
#include <unordered_map>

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

// triangulate() with the results kept: outlines built from the same Hough lines share corners,
// and pairing every left outline with every right one meets the same corner pair many times.
// Keys are the exact pixel values (a shared corner is computed once, bit for bit the same).
class TriangulationCache {
 public:
  TriangulationCache(const cv::Matx34d& P_L, const cv::Matx34d& P_R) : P_L_(P_L), P_R_(P_R) {}
  const Triangulated& operator()(const cv::Point2d& x_L, const cv::Point2d& x_R);

 private:
  struct Key {
    double v[4];
    bool operator==(const Key& o) const { return std::memcmp(v, o.v, sizeof v) == 0; }
  };
  struct Hash {
    size_t operator()(const Key& k) const;
  };
  cv::Matx34d P_L_, P_R_;
  std::unordered_map<Key, Triangulated, Hash> done_;
};

// Depth of X along the optical axis of P (positive in front of the camera).
double depth(const cv::Matx34d& P, const cv::Vec3d& X);

}  // namespace rovis::camera
