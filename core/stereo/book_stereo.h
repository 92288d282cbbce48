#pragma once
// Stereo stage (paper Section III.D): match each left book outline to its right counterpart,
// triangulate the four corners by SVD and compute the object frame and Euler angles.
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"
#include "camera/triangulation.h"
#include "common/object_frame.h"
#include "common/quad.h"

namespace rovis::stereo {

struct StereoOptions {
  double max_epipolar_px = 2.5;      // mean distance of the corners to their epipolar lines
  double max_reprojection_px = 2.0;  // RMS reprojection error of the triangulated corners
  double min_ncc = 0.8;              // appearance agreement of the cover between the views
  double max_corner_angle_error_deg = 15.0;  // the 3D quad must be a rectangle
  double max_nonplanarity = 0.04;    // gap between the diagonals over the mean diagonal
  double min_side_m = 0.03, max_side_m = 0.8;  // plausible book sizes
  void check() const;
};

// Plane n . X = d in world coordinates, n a unit normal pointing to the cameras' side.
struct Plane {
  cv::Vec3d n;
  double d = 0;
  double signedDistance(const cv::Vec3d& X) const { return n.dot(X) - d; }
};

// Mean signed distance of a book's four corners from `plane` (its height above the desk), summed
// in corner order: every stage that compares heights gets the same number.
inline double meanHeight(const Plane& plane, const Corners3& X) {
  double h = 0;
  for (const cv::Vec3d& P : X) h += plane.signedDistance(P) / 4;
  return h;
}

// Where the ray of ideal pixel x of camera P meets `plane`; nullopt when it runs parallel to it.
std::optional<cv::Vec3d> backProject(const cv::Matx34d& P, const cv::Point2d& x, const Plane& plane);

// backProject() for many pixels of one camera: its centre and the inverse of P's left 3x3
// computed once (the same arithmetic, the same results).
class RayCaster {
 public:
  explicit RayCaster(const cv::Matx34d& P);
  std::optional<cv::Vec3d> onPlane(const cv::Point2d& x, const Plane& plane) const;

 private:
  cv::Vec3d C_;
  cv::Matx33d M_inv_;
};

// Least-squares plane through points (>= 3), its normal turned towards `viewpoint`.
std::optional<Plane> fitPlane(const std::vector<cv::Vec3d>& pts, const cv::Vec3d& viewpoint);

struct StereoBook {
  Quad left, right;        // ideal (undistorted) pixels, corresponding corners
  Corners3 corners_world;
  ObjectFrame frame;
  double epipolar_px = 0;  // mean corner distance to the epipolar lines
  double reprojection_px = 0;
  double ncc = 0;
  double corner_angle_error_deg = 0;  // worst deviation of a 3D corner angle from 90 degrees
  double nonplanarity = 0;
};

// Mean symmetric epipolar distance of corresponding ideal pixels under F (x_R^T F x_L = 0).
double epipolarDistance(const cv::Matx33d& F, const cv::Point2d& xl, const cv::Point2d& xr);

// Triangulates corresponding corners (ideal pixels) and checks the 3D shape against the options
// (epipolar and reprojection error, side lengths, corner angles, planarity); nullopt if it fails
// a check. No appearance check and no frame (ncc = 0): the first half of reconstructBook.
// With `cache`, corner pairs met before are not triangulated again (same results).
std::optional<StereoBook> triangulateBook(const camera::StereoCalibration& calib,
                                          const cv::Matx33d& F, const Quad& ideal_left,
                                          const Quad& ideal_right, const StereoOptions& options,
                                          camera::TriangulationCache* cache = nullptr);

// triangulateBook, then the appearance check and the object frame: the finished book, or
// nullopt if it fails a check. `grey_L`/`grey_R` and the delivered (distorted) quads are used
// for the appearance check (NCC of the cover sampled on a grid in both views).
std::optional<StereoBook> reconstructBook(const camera::StereoCalibration& calib,
                                          const cv::Matx33d& F, const Quad& ideal_left,
                                          const Quad& ideal_right, const cv::Mat& grey_L,
                                          const cv::Mat& grey_R, const Quad& image_left,
                                          const Quad& image_right, const StereoOptions& options);

// Best cyclic shift s of the right quad (right[(i + s) % 4] pairs with left[i]) by epipolar
// distance; returns the mean distance for that shift.
double bestShift(const cv::Matx33d& F, const Quad& left, const Quad& right, int* shift);

// The same for many pairs: each quad's four epipolar lines in the other view are computed once.
struct EpipolarQuad {
  Quad corners;                   // ideal pixels
  std::array<cv::Vec3d, 4> lines; // epipolar lines in the other image, (a, b) of unit length
  static EpipolarQuad left(const cv::Matx33d& F, const Quad& q);   // lines F x
  static EpipolarQuad right(const cv::Matx33d& F, const Quad& q);  // lines F^T x'
};
double bestShift(const EpipolarQuad& left, const EpipolarQuad& right, int* shift);

// Normalised cross-correlation of two quads, sampled on an n x n grid through the homography
// between them, over the quad and a 4 % margin around it.
double quadNcc(const cv::Mat& grey_a, const Quad& a, const cv::Mat& grey_b, const Quad& b,
               int n = 20);
// quadNcc in two halves, for one quad compared with many: the grey values on quadNcc's grid
// (NaN where the grid leaves the image), and the correlation of two such sample sets.
std::vector<double> sampleQuad(const cv::Mat& grey, const Quad& q, int n);
double sampledNcc(const std::vector<double>& a, const std::vector<double>& b);
// The grid size reconstructBook compares covers on.
constexpr int kCoverGrid = 24;

}  // namespace rovis::stereo
