// The calibration model and triangulation on a real stereo camera: OpenCV's stereo chessboard
// sample (13 pairs, 640x480, 9x6 inner corners; ../shared/data). The rig is calibrated
// (camera/chessboard_calibration.h: OpenCV per camera, then stereo), written and read back in our format (P_L, P_R, K, D), and the board's corners are
// reconstructed with our undistortion and SVD triangulation: they must lie on a plane with the
// board's 25 mm squares.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../../support/opencv_sample.h"
#include "camera/chessboard_calibration.h"
#include "camera/stereo_calibration.h"
#include "camera/triangulation.h"
#include "stereo/book_stereo.h"
#include "../../support/temp_dir.h"

namespace rovis::camera {
namespace {

namespace fs = std::filesystem;

TEST(RealStereo, ChessboardReconstructionFromOpenCvSample) {
  const std::vector<ChessboardPair> pairs = test::openCvStereoSample();
  if (pairs.empty()) GTEST_SKIP() << "shared test data not found at " << test::openCvStereoSampleDir();
  const cv::Size board(9, 6);
  const double square = 0.025;  // metres, as in OpenCV's own sample run
  ChessboardOptions o;
  o.inner_corners = board;
  o.square_m = square;
  const ChessboardCalibration cal = calibrateChessboard(pairs, o);  // world = left camera
  ASSERT_EQ(cal.used.size(), 13u);  // OpenCV's stereo_calib finds all 13 pairs
  // The sample's published figures (data README): about 0.4-0.5 px per camera, 0.63 px stereo,
  // baseline about 3.34 squares.
  EXPECT_LT(cal.rms_left_px, 0.6);
  EXPECT_LT(cal.rms_right_px, 0.6);
  EXPECT_LT(cal.rms_stereo_px, 1.0);
  EXPECT_NEAR(cal.baseline_m / square, 3.34, 0.2);
  std::vector<std::vector<cv::Point2f>> left, right;
  for (const auto& p : pairs) {
    std::vector<cv::Point2f> cl, cr;
    if (!findChessboard(p.left, board, &cl) || !findChessboard(p.right, board, &cr)) continue;
    left.push_back(cl);
    right.push_back(cr);
  }
  ASSERT_EQ(left.size(), 13u);

  // Into our file format and back.
  const StereoCalibration& c = cal.calib;
  const rovis::test::TempDir temp("real");
  const std::string path = temp.file("rig.yml");
  saveCalibration(c, path);
  const StereoCalibration loaded = loadCalibration(path);

  double worst_plane = 0, sum_side = 0, sum_sq_plane = 0, worst_vs_opencv = 0;
  int sides = 0, points = 0;
  for (size_t v = 0; v < left.size(); ++v) {
    std::vector<cv::Point2d> pl(left[v].begin(), left[v].end()), pr(right[v].begin(), right[v].end());
    const auto ul = loaded.undistortLeft(pl), ur = loaded.undistortRight(pr);
    std::vector<cv::Vec3d> X;
    for (size_t i = 0; i < ul.size(); ++i) {
      const Triangulated tr = triangulate(loaded.P_L, loaded.P_R, ul[i], ur[i]);
      ASSERT_TRUE(tr.in_front);
      EXPECT_LT(tr.reprojection_px, 2.0);
      X.push_back(tr.X);
    }
    const auto plane = stereo::fitPlane(X, {0, 0, 0});
    ASSERT_TRUE(plane);
    for (const auto& p : X) {
      worst_plane = std::max(worst_plane, std::abs(plane->signedDistance(p)));
      sum_sq_plane += plane->signedDistance(p) * plane->signedDistance(p);
      ++points;
    }
    // Same points through OpenCV's own triangulation.
    cv::Mat H;
    cv::triangulatePoints(cv::Mat(loaded.P_L), cv::Mat(loaded.P_R), cv::Mat(ul).reshape(1).t(),
                          cv::Mat(ur).reshape(1).t(), H);
    for (int i = 0; i < H.cols; ++i) {
      const cv::Vec3d Y(H.at<double>(0, i) / H.at<double>(3, i), H.at<double>(1, i) / H.at<double>(3, i),
                        H.at<double>(2, i) / H.at<double>(3, i));
      worst_vs_opencv = std::max(worst_vs_opencv, cv::norm(Y - X[i]));
    }
    for (int y = 0; y < board.height; ++y)
      for (int x = 0; x + 1 < board.width; ++x) {
        sum_side += cv::norm(X[y * board.width + x + 1] - X[y * board.width + x]);
        ++sides;
      }
  }
  std::printf("plane RMS %.2f mm, worst %.2f mm; mean square %.3f mm; ours vs OpenCV %.3f mm\n",
              1000 * std::sqrt(sum_sq_plane / points), 1000 * worst_plane, 1000 * sum_side / sides,
              1000 * worst_vs_opencv);
  EXPECT_LT(worst_vs_opencv, 0.0001);
  EXPECT_LT(std::sqrt(sum_sq_plane / points), 0.001);  // boards flat to 1 mm RMS (0.57 measured)
  EXPECT_LT(worst_plane, 0.015);
  EXPECT_NEAR(sum_side / sides, square, 0.0002);  // squares 25 +- 0.2 mm (25.04 measured)
}

}  // namespace
}  // namespace rovis::camera
