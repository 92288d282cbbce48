#pragma once
// Stereo calibration from chessboard pairs (OpenCV's calibrateCamera per camera, then
// stereoCalibrate with the intrinsics fixed), into the chain's model: P_L, P_R, K and D of both
// cameras. The world is the left camera's frame unless the left camera's pose in the robot base
// is given (from a hand-eye calibration): then the world is the robot base, as the paper's
// Q_L, Q_R are.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"

namespace rovis::camera {

struct ChessboardOptions {
  cv::Size inner_corners{9, 6};  // corners where four squares meet, along x and y
  double square_m = 0.025;       // side of one square
  bool fix_aspect_ratio = false; // fx = fy (cameras with square pixels and few views)
  // OpenCV's rational model (k1..k6, p1, p2: 8 coefficients) instead of k1 k2 p1 p2 k3: for
  // wide-angle lenses, given views that reach the image corners.
  bool rational_model = false;
  // A pair whose stereo reprojection RMS exceeds outlier_factor times the median and
  // outlier_min_px is left out, and the rig calibrated again without it (once, while 3 pairs
  // remain): a pair whose images show the board in two poses (cameras not triggered together)
  // or a wrong detection.
  // With the board asked for found in fewer than 3 pairs, calibrate with the board the images
  // hold instead (the board size not given; ChessboardCalibration::board_size_found).
  bool find_board_size = false;
  bool drop_outlier_pairs = true;
  double outlier_factor = 3.0;
  double outlier_min_px = 1.0;
  void check() const;            // throws rovis::Error(kBadArgument)
};

struct ChessboardPair {
  std::string name;        // for the report (e.g. the file name's common part)
  cv::Mat left, right;     // 8-bit grey or BGR, one size for every pair
};

struct ChessboardCalibration {
  StereoCalibration calib;
  cv::Size inner_corners;          // the board calibrated with
  bool board_size_found = false;   // ... found in the images, not the one asked for
  double rms_left_px = 0, rms_right_px = 0;  // calibrateCamera's reprojection RMS
  double rms_stereo_px = 0;                  // stereoCalibrate's
  double mean_epipolar_px = 0;  // mean distance of a corner to its partner's epipolar line
  double baseline_m = 0;        // distance of the camera centres
  // Reprojection RMS of each used pair (in the order of `used`), left and right camera: the pair
  // far above the others is the one to look at (a blurred or bent board, a wrong detection).
  struct PairError {
    std::string name;
    double left_px = 0, right_px = 0;
    double stereo_px = 0;  // in stereoCalibrate, the worse of the two images
  };
  std::vector<PairError> per_pair;
  std::vector<PairError> dropped;    // left out as outliers (ChessboardOptions::drop_outlier_pairs)
  std::vector<std::string> used;     // pairs with the board found in both images
  std::vector<std::string> skipped;  // pairs without it in one of them
  std::vector<std::string> reordered;  // used pairs whose right corners came turned (matchBoardOrder)
};

// The board's inner corners in one 8-bit grey image, refined to sub-pixel, row by row from the
// first corner OpenCV reports; false when the whole board is not found.
bool findChessboard(const cv::Mat& grey, cv::Size inner_corners, std::vector<cv::Point2f>* corners);

// OpenCV reports a board's corners row by row from either end: the same board can come out
// turned by 180 degrees in the other image of a pair, which makes the stereo calibration
// nonsense. With both cameras upright (a stereo rig), the first-to-last corner directions of
// the two views agree; where they point more away from each other than along, the right view's
// order is reversed (a 180 degree turn maps a board that is not square onto itself). True when
// it was reversed.
bool matchBoardOrder(const std::vector<cv::Point2f>& left, std::vector<cv::Point2f>* right);

// Throws rovis::Error: kBadArgument for bad options or fewer than 3 pairs with the board in both
// images (naming how many had it), kBadImage for empty images or sizes that differ, and
// kBadCalibration when the optimisation gives non-finite values or world_from_left is not a
// rigid transform (4x4, orthonormal rotation with determinant +1, last row 0 0 0 1).
ChessboardCalibration calibrateChessboard(const std::vector<ChessboardPair>& pairs,
                                          const ChessboardOptions& options,
                                          const std::optional<cv::Matx44d>& world_from_left = std::nullopt);

// Reads a 4x4 rigid transform stored under `key` in an OpenCV FileStorage file; throws
// rovis::Error (kFileNotFound, kCorruptFile, kBadCalibration) naming the file and key.
cv::Matx44d loadRigidTransform(const std::string& path, const std::string& key);

}  // namespace rovis::camera
