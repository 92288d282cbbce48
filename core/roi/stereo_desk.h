#pragma once
// The desk without its marker: the plane and extent of the desk top found in the stereo pair
// itself. The paper finds the desk by its marker (Section II); when the marker is in neither
// view, or in one only, or the desk has none, the chain needs the same three things the marker
// gives it: the desk plane (heights of the books above it), the homography of planes parallel to
// it (right angles measured on the books, not in the image), and the desk's extent in each image
// (the ROI). They are measured here:
//  1. both images are rectified with the calibration (P_L, P_R decomposed; lens distortion
//     removed) and scaled down to working_width_px, and a semi-global block matcher gives a
//     disparity wherever there is texture;
//  2. the disparities are triangulated to world points, and a RANSAC search takes the plane
//     that explains most of them, counted with weights that favour the image centre (a camera
//     pointed at the desk sees the floor and the room at the image's edges);
//  3. that is repeated on the points left over, for up to four planes (desk, floor, walls, a
//     large book); the desk carries objects but lies on nothing, so a plane with another one
//     parallel under it (within max_object_height_m) is a book's top, and of the other planes
//     the nearest to the camera is the desk (the floor and the room lie beyond it); only level
//     planes count (normal near the world's Z axis, the robot base's vertical);
//  4. the desk's extent is the convex hull of the largest connected region of points on the desk
//     plane or on objects on it (up to max_object_height_m), in the plane's coordinates.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"
#include "common/image_roi.h"

namespace rovis::roi {

struct StereoDeskOptions {
  bool enabled = true;              // used by the chain when the marker is not in both views
  int working_width_px = 512;       // rectified images this wide are matched
  double min_depth_m = 0.3;         // nearest distance searched (sets the disparity range)
  double max_depth_m = 3.0;         // farther points are the room, not the desk
  int block_px = 5;                 // matching window (odd)
  // A point is on the plane within inlier_disparity_px of its disparity (the matcher's error is
  // about constant in disparity, so the band widens with distance squared in metres).
  double inlier_disparity_px = 0.5;
  int ransac_iterations = 400;
  uint64_t seed = 1;                // RANSAC sample order (deterministic)
  // A plane must hold at least this fraction of the matched points (weighted), and the desk's
  // points must cover at least min_plane_fraction of the image (a book on a plain background
  // is no desk).
  double min_inlier_fraction = 0.12;
  double min_plane_fraction = 0.05;
  // The desk region (step 4) must fill at least this solid angle of the view and cover at
  // least this area on the plane. Where the desk itself has no texture, the only level plane
  // matched may be a book's top, or the matcher's fill-in across a plain background (a book
  // rendered on one, BookStereo.ChainOnRenderedPair: 0.23 sr, while the simulated desks fill
  // 0.33 sr and more at f = 820 px). A solid angle, not a share of the image: a wider lens sees
  // the same desk smaller (f = 650 px at 1024: 19-21 % of the image, which a share of 25 % had
  // refused on every scene; 0.29 sr is that 25 % at 820 px). And an area: the largest books'
  // tops are about 0.08 m^2, an atlas 0.13, the simulated desk's visible part 0.3-0.5.
  double min_region_solid_angle_sr = 0.29;
  double min_region_area_m2 = 0.15;
  // A plane with another one under it, parallel within max_layer_tilt_deg, between
  // min_layer_gap_m and max_object_height_m below its centre, is a book's top.
  double max_layer_tilt_deg = 10.0;
  // Desks are level: only planes whose normal is within this of the world's Z axis (the robot
  // base's vertical) can be one. When the world is the left camera's frame (P_L = K [I | 0], as
  // a stereo calibration without the rig's pose in the robot base gives it: `rovis-cli
  // calibrate` without --world-from-left), within this of "up" for some pitch of a camera that
  // looks at the desk from above with little roll (levelAngle).
  double max_tilt_from_z_deg = 30.0;
  double min_layer_gap_m = 0.008;
  double max_object_height_m = 0.15;  // objects on the desk: up to this high above it
  // The desk plane must face the camera: its normal within this angle of the line of sight to
  // the desk's centre (a desk seen edge-on cannot be measured, a wall is no desk).
  double max_view_angle_deg = 80.0;

  void check() const;  // throws rovis::Error(kBadArgument)
};

struct StereoDesk {
  cv::Vec3d n;       // unit normal, pointing to the left camera's side
  double d = 0;      // n . X = d on the plane (world metres)
  cv::Vec3d origin;  // a point on the plane (the desk region's centroid)
  cv::Vec3d e1, e2;  // orthonormal directions in the plane, e1 x e2 = n
  std::vector<cv::Point2d> polygon;  // the desk region, convex, in (e1, e2) metres about origin
  int matched_points = 0;            // points with a disparity
  int plane_points = 0;              // of those on the plane
  double rms_m = 0;                  // their distance from the plane, RMS

  cv::Vec3d toWorld(const cv::Point2d& uv) const { return origin + e1 * uv.x + e2 * uv.y; }
  // Homography from the plane's (e1, e2) coordinates to the ideal pixels of P: right angles
  // and parallels on any plane parallel to the desk map through its inverse to true ones.
  cv::Matx33d imageFromPlane(const cv::Matx34d& P) const;
};

// How far a plane with this normal is from level, in radians (towards_camera: from the plane to
// the left camera). With the robot base as the world: the angle to its Z axis. With the left
// camera's frame as the world (camera_world), where the vertical is not known: the angle to the
// nearest "up" of a camera without roll pitched down by 0-90 degrees, (0, -cos t, -sin t) in the
// camera's frame (y down in the image); 90 degrees for a normal with no upward part at any pitch
// (the underside of a table, the ceiling).
double levelAngle(const cv::Vec3d& normal, const cv::Vec3d& towards_camera, bool camera_world);

// Throws rovis::Error(kNotFound) with the reason when no desk plane is found (too little
// texture to match, no plane that holds enough points, a plane seen edge-on), kBadImage for
// images that are empty, not 8-bit grey, or not both of the calibration's size, kBadCalibration
// for a rig whose cameras are not side by side (rectified epipolar lines must be rows)
// (camera::rectifyPair).
StereoDesk deskFromStereo(const cv::Mat& grey_L, const cv::Mat& grey_R,
                          const camera::StereoCalibration& calib, const StereoDeskOptions& o = {});

// The desk region of `desk` in one view (P_L or P_R with that view's lens): the polygon
// projected (and distorted), grown by margin_px + 3 % of its diagonal like the marker's desk
// ROI, with the plane's homography. Throws rovis::Error(kNotFound) when it is not in view.
ImageRoi stereoDeskRoi(const StereoDesk& desk, const camera::StereoCalibration& calib, bool left,
                       double margin_px);

}  // namespace rovis::roi
