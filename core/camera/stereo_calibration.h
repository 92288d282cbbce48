#pragma once
// The stereo rig's calibration: the paper's projection matrices Q_L, Q_R (here P_L, P_R), which map
// homogeneous world points (metres, world = robot base) to homogeneous pixels, plus optional
// intrinsics and lens distortion. With distortion given, observed (distorted) pixels are
// undistorted into the ideal pinhole image of P before triangulation.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace rovis::camera {

struct Lens {
  cv::Matx33d K;  // intrinsics of the ideal image that P projects into
  cv::Mat D;      // distortion coefficients in OpenCV's order (k1 k2 p1 p2 [k3 ...]), 1xN double
};

struct CameraPose {
  cv::Matx33d K, R;
  cv::Vec3d t;
};

struct StereoCalibration {
  cv::Matx34d P_L;  // world -> left image, pixels
  cv::Matx34d P_R;  // world -> right image, pixels
  cv::Size image_size;
  std::optional<Lens> lens_L;  // present when the file has K_L and D_L
  std::optional<Lens> lens_R;

  // Throws rovis::Error(kBadCalibration) naming the first problem: non-finite entries, a
  // projection matrix whose left 3x3 block is singular, coincident camera centres, cameras more
  // than kMaxBaselineM apart (a world in millimetres), a non-positive image size, or a
  // singular K.
  void check() const;
  static constexpr double kMaxBaselineM = 5.0;

  // Camera centre in world coordinates (the right null vector of P).
  static cv::Vec3d cameraCentre(const cv::Matx34d& P);

  // Fundamental matrix F with x_R^T F x_L = 0 (ideal, undistorted pixels).
  cv::Matx33d fundamental() const;

  // Distorted pixels of the left (or right) camera -> ideal pixels of P. Identity without a lens.
  std::vector<cv::Point2d> undistortLeft(const std::vector<cv::Point2d>& px) const;
  std::vector<cv::Point2d> undistortRight(const std::vector<cv::Point2d>& px) const;

  // Whether the left (right) lens has non-zero distortion coefficients: the (un)distort
  // functions are the identity otherwise.
  bool distortsLeft() const;
  bool distortsRight() const;

  // Ideal pixels of P -> delivered (distorted) pixels. Identity without a lens.
  std::vector<cv::Point2d> distortLeft(const std::vector<cv::Point2d>& px) const;
  std::vector<cv::Point2d> distortRight(const std::vector<cv::Point2d>& px) const;

  // World point -> pixel of P (ideal, no distortion applied).
  static cv::Point2d project(const cv::Matx34d& P, const cv::Vec3d& X);

  // P = s K [R | t] (any scale s, also negative) with K upper triangular, positive diagonal,
  // K(2,2) = 1, R a rotation.
  static CameraPose decompose(const cv::Matx34d& P);
  // The camera of P in the world: the rigid transform X_world = T X_camera (x right, y down in
  // the image, z along the optical axis), from decompose(P).
  static cv::Matx44d worldFromCamera(const cv::Matx34d& P);
  // Whether P maps the world as the camera's own frame: P = s K [I | 0].
  static bool isCameraFrame(const cv::Matx34d& P);
  // The same rig with the left camera's frame as the world (P_L = K_L [I | 0]), as a stereo
  // calibration from chessboards alone gives it; *world_from_left, when given, receives the
  // transform that takes its world points back into this one's world.
  StereoCalibration inLeftCameraFrame(cv::Matx44d* world_from_left = nullptr) const;
};

// Reads an OpenCV FileStorage file (.yml, .yaml, .xml, also .gz) with keys P_L, P_R (3x4),
// image_width, image_height and optionally K_L, D_L, K_R, D_R. Throws rovis::Error with
// kFileNotFound, kCorruptFile or kBadCalibration and a message naming the file and key.
StereoCalibration loadCalibration(const std::string& path);

// Writes the same keys; throws rovis::Error(kFileNotFound) when the file cannot be written.
void saveCalibration(const StereoCalibration& calib, const std::string& path);

}  // namespace rovis::camera
