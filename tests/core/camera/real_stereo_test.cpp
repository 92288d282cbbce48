// The calibration model and triangulation on a real stereo camera: OpenCV's stereo chessboard
// sample (13 pairs, 640x480, 9x6 inner corners; ../shared/data). The rig is calibrated with
// OpenCV, written and read back in our format (P_L, P_R, K, D), and the board's corners are
// reconstructed with our undistortion and SVD triangulation: they must lie on a plane with the
// board's 25 mm squares.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/stereo_calibration.h"
#include "camera/triangulation.h"
#include "stereo/book_stereo.h"

namespace rovis::camera {
namespace {

namespace fs = std::filesystem;

TEST(RealStereo, ChessboardReconstructionFromOpenCvSample) {
  const fs::path dir = fs::path(ROVIS_TEST_DATA_DIR) / "opencv-stereo-chessboard";
  if (!fs::exists(dir / "left01.jpg")) GTEST_SKIP() << "shared test data not found at " << dir;
  const cv::Size board(9, 6);
  const double square = 0.025;  // metres, as in OpenCV's own sample run
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> left, right;
  cv::Size size;
  for (int i = 1; i <= 14; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%02d.jpg", i);
    const cv::Mat l = cv::imread((dir / ("left" + std::string(name))).string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat r = cv::imread((dir / ("right" + std::string(name))).string(), cv::IMREAD_GRAYSCALE);
    if (l.empty() || r.empty()) continue;  // there is no pair 10
    size = l.size();
    std::vector<cv::Point2f> cl, cr;
    if (!cv::findChessboardCorners(l, board, cl) || !cv::findChessboardCorners(r, board, cr)) continue;
    const auto crit = cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01);
    cv::cornerSubPix(l, cl, {11, 11}, {-1, -1}, crit);
    cv::cornerSubPix(r, cr, {11, 11}, {-1, -1}, crit);
    std::vector<cv::Point3f> obj;
    for (int y = 0; y < board.height; ++y)
      for (int x = 0; x < board.width; ++x) obj.emplace_back(x * square, y * square, 0.f);
    object.push_back(obj);
    left.push_back(cl);
    right.push_back(cr);
  }
  ASSERT_EQ(object.size(), 13u);  // OpenCV's stereo_calib finds all 13 pairs

  cv::Mat K1, D1, K2, D2, R, T, E, F;
  const double rms_l = cv::calibrateCamera(object, left, size, K1, D1, cv::noArray(), cv::noArray());
  const double rms_r = cv::calibrateCamera(object, right, size, K2, D2, cv::noArray(), cv::noArray());
  const double rms = cv::stereoCalibrate(object, left, right, K1, D1, K2, D2, size, R, T, E, F,
                                         cv::CALIB_FIX_INTRINSIC);
  // The sample's published figures (data README): about 0.4-0.5 px per camera, 0.63 px stereo,
  // baseline about 3.34 squares.
  EXPECT_LT(rms_l, 0.6);
  EXPECT_LT(rms_r, 0.6);
  EXPECT_LT(rms, 1.0);
  EXPECT_NEAR(cv::norm(T) / square, 3.34, 0.2);

  // Into our model: world = left camera frame.
  StereoCalibration c;
  c.image_size = size;
  const cv::Matx33d KL(K1), KR(K2), RR(R);
  const cv::Vec3d t(T);
  c.P_L = KL * cv::Matx34d(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0);
  c.P_R = KR * cv::Matx34d(RR(0, 0), RR(0, 1), RR(0, 2), t[0], RR(1, 0), RR(1, 1), RR(1, 2), t[1],
                           RR(2, 0), RR(2, 1), RR(2, 2), t[2]);
  c.lens_L = Lens{KL, D1.reshape(1, 1)};
  c.lens_R = Lens{KR, D2.reshape(1, 1)};
  const std::string path = (fs::temp_directory_path() / ("rovis_real_" + std::to_string(::getpid()) + ".yml")).string();
  saveCalibration(c, path);
  const StereoCalibration loaded = loadCalibration(path);
  fs::remove(path);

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
