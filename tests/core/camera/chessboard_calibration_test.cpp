// Stereo calibration from chessboard pairs (camera/chessboard_calibration.h): on pairs rendered
// through a known rig (exact oracle, no data needed), on OpenCV's real stereo sample
// (../shared/data, published figures), and on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../../support/chessboard.h"
#include "../../support/opencv_sample.h"
#include "camera/chessboard_calibration.h"
#include "camera/triangulation.h"
#include "common/error.h"
#include "../../support/temp_dir.h"

namespace rovis::camera {
namespace {

namespace fs = std::filesystem;

constexpr double kSquare = test::kBoardSquare;

struct SyntheticRig : test::SyntheticStereoBoards {
  std::vector<ChessboardPair> pairs;
  SyntheticRig() {
    for (size_t i = 0; i < views.size(); ++i) pairs.push_back({std::to_string(i), views[i].first, views[i].second});
  }
};

TEST(ChessboardCalibration, RecoversASyntheticRig) {
  const SyntheticRig rig;
  ChessboardOptions o;
  o.square_m = kSquare;
  const ChessboardCalibration c = calibrateChessboard(rig.pairs, o);
  EXPECT_EQ(c.used.size(), rig.pairs.size());
  EXPECT_LT(c.rms_left_px, 0.2);
  EXPECT_LT(c.rms_stereo_px, 0.3);
  EXPECT_LT(c.mean_epipolar_px, 0.15);
  EXPECT_NEAR(c.baseline_m, cv::norm(rig.t_rl), 0.002);  // 2 % of the baseline
  const cv::Matx33d& K = c.calib.lens_L->K;
  EXPECT_NEAR(K(0, 0), 600, 6);
  EXPECT_NEAR(K(1, 1), 600, 6);
  EXPECT_NEAR(K(0, 2), 319.5, 4);
  EXPECT_NEAR(K(1, 2), 239.5, 4);
  // World = left camera: P_L = K [I | 0], and a point in front triangulates back.
  EXPECT_LT(cv::norm(StereoCalibration::cameraCentre(c.calib.P_L)), 1e-9);
  const cv::Vec3d X(0.05, -0.02, 0.6);
  const cv::Point2d xl = StereoCalibration::project(rig.K * cv::Matx34d::eye(), X);
  const cv::Matx34d Pr(rig.R_rl(0, 0), rig.R_rl(0, 1), rig.R_rl(0, 2), rig.t_rl[0], rig.R_rl(1, 0), rig.R_rl(1, 1),
                       rig.R_rl(1, 2), rig.t_rl[1], rig.R_rl(2, 0), rig.R_rl(2, 1), rig.R_rl(2, 2), rig.t_rl[2]);
  const cv::Point2d xr = StereoCalibration::project(rig.K * Pr, X);
  const auto ul = c.calib.undistortLeft({xl}), ur = c.calib.undistortRight({xr});
  EXPECT_LT(cv::norm(triangulate(c.calib.P_L, c.calib.P_R, ul[0], ur[0]).X - X), 0.006);

  // With the left camera's pose in the robot base, the world is the base.
  cv::Matx44d world_from_left = cv::Matx44d::eye();
  const cv::Matx33d Rw = test::rotation(0.2, -1.0, 0.4);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) world_from_left(i, j) = Rw(i, j);
  }
  world_from_left(0, 3) = 0.1, world_from_left(1, 3) = 0.2, world_from_left(2, 3) = 0.9;
  const ChessboardCalibration b = calibrateChessboard(rig.pairs, o, world_from_left);
  EXPECT_LT(cv::norm(StereoCalibration::cameraCentre(b.calib.P_L) - cv::Vec3d(0.1, 0.2, 0.9)), 1e-9);
  const auto t = triangulate(b.calib.P_L, b.calib.P_R, ul[0], ur[0]);
  const cv::Vec3d Xw = Rw * X + cv::Vec3d(0.1, 0.2, 0.9);
  EXPECT_LT(cv::norm(t.X - Xw), 0.006);
}

// Each used pair's reprojection RMS: small on exact renders, and together the overall RMS
// calibrateCamera reports (every view has the same number of corners).
TEST(ChessboardCalibration, PerPairErrorsMakeUpTheOverallOne) {
  const SyntheticRig rig;
  ChessboardOptions o;
  o.square_m = kSquare;
  const ChessboardCalibration c = calibrateChessboard(rig.pairs, o);
  ASSERT_EQ(c.per_pair.size(), c.used.size());
  double ss_l = 0, ss_r = 0;
  for (size_t i = 0; i < c.per_pair.size(); ++i) {
    EXPECT_EQ(c.per_pair[i].name, c.used[i]);
    EXPECT_LT(c.per_pair[i].left_px, 0.3);
    EXPECT_LT(c.per_pair[i].right_px, 0.3);
    ss_l += c.per_pair[i].left_px * c.per_pair[i].left_px;
    ss_r += c.per_pair[i].right_px * c.per_pair[i].right_px;
  }
  const double n = static_cast<double>(c.per_pair.size());
  EXPECT_NEAR(std::sqrt(ss_l / n), c.rms_left_px, 1e-6);
  EXPECT_NEAR(std::sqrt(ss_r / n), c.rms_right_px, 1e-6);
}

// A pair whose right image shows the board in another pose (cameras not triggered together):
// each camera alone fits it, the pair does not. It is left out and the rig is the same as
// without it; kept, it spoils the baseline.
TEST(ChessboardCalibration, APairWithTheBoardMovedBetweenItsImagesIsLeftOut) {
  const SyntheticRig rig;
  std::vector<ChessboardPair> pairs = rig.pairs;
  pairs[3].right = rig.pairs[6].right;
  ChessboardOptions o;
  o.square_m = kSquare;
  const ChessboardCalibration c = calibrateChessboard(pairs, o);
  ASSERT_EQ(c.dropped.size(), 1u);
  EXPECT_EQ(c.dropped[0].name, "3");
  EXPECT_GT(c.dropped[0].stereo_px, 5.0);
  EXPECT_EQ(c.used.size(), pairs.size() - 1);
  EXPECT_EQ(std::count(c.used.begin(), c.used.end(), "3"), 0);
  EXPECT_LT(c.rms_stereo_px, 0.3);
  EXPECT_NEAR(c.baseline_m, cv::norm(rig.t_rl), 0.002);
  for (const auto& p : c.per_pair) EXPECT_LT(p.stereo_px, 0.5) << p.name;

  o.drop_outlier_pairs = false;
  const ChessboardCalibration kept = calibrateChessboard(pairs, o);
  EXPECT_TRUE(kept.dropped.empty());
  EXPECT_EQ(kept.used.size(), pairs.size());
  EXPECT_GT(kept.rms_stereo_px, 1.0);
  // Good pairs are never left out: the exact rig keeps all of them.
  o.drop_outlier_pairs = true;
  EXPECT_TRUE(calibrateChessboard(rig.pairs, o).dropped.empty());
  o.outlier_factor = 0.5;
  EXPECT_THROW(calibrateChessboard(rig.pairs, o), Error);
}

// Asked for a board the images do not hold: with find_board_size the one they hold is used
// (calibrate without --board), without it the error names it.
TEST(ChessboardCalibration, TheBoardTheImagesHoldWhenTheSizeIsNotGiven) {
  const SyntheticRig rig;
  ChessboardOptions o;
  o.square_m = kSquare;
  o.inner_corners = {7, 5};
  o.find_board_size = true;
  const ChessboardCalibration c = calibrateChessboard(rig.pairs, o);
  EXPECT_TRUE(c.board_size_found);
  EXPECT_EQ(c.inner_corners, cv::Size(9, 6));
  EXPECT_EQ(c.used.size(), rig.pairs.size());
  EXPECT_NEAR(c.baseline_m, cv::norm(rig.t_rl), 0.002);
  o.find_board_size = false;
  try {
    calibrateChessboard(rig.pairs, o);
    ADD_FAILURE() << "a 7x5 board was found";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("9x6"), std::string::npos) << e.what();
  }
  o.inner_corners = {9, 6};
  const ChessboardCalibration asked = calibrateChessboard(rig.pairs, o);
  EXPECT_FALSE(asked.board_size_found);
  EXPECT_EQ(asked.inner_corners, cv::Size(9, 6));
}

// The rational model: 8 coefficients per lens, the same rig, and a file that reads back.
TEST(ChessboardCalibration, RationalModel) {
  const SyntheticRig rig;
  ChessboardOptions o;
  o.square_m = kSquare;
  o.rational_model = true;
  const ChessboardCalibration c = calibrateChessboard(rig.pairs, o);
  ASSERT_TRUE(c.calib.lens_L && c.calib.lens_R);
  EXPECT_EQ(c.calib.lens_L->D.total(), 8u);
  EXPECT_EQ(c.calib.lens_R->D.total(), 8u);
  EXPECT_LT(c.rms_stereo_px, 0.3);
  EXPECT_NEAR(c.baseline_m, cv::norm(rig.t_rl), 0.002);
  const test::TempDir t("rational");
  saveCalibration(c.calib, t.file("c.yml"));
  const StereoCalibration back = loadCalibration(t.file("c.yml"));
  ASSERT_TRUE(back.lens_L);
  EXPECT_EQ(cv::norm(back.lens_L->D, c.calib.lens_L->D, cv::NORM_INF), 0);
}

// The same board reported from the other end in the right image (OpenCV may start either way)
// is turned back; one reported alike is left as it is. On the real sample no pair needs it.
TEST(ChessboardCalibration, TheRightViewsCornersFollowTheLeftOnes) {
  const SyntheticRig rig;
  const ChessboardOptions o;
  for (const ChessboardPair& p : rig.pairs) {
    ASSERT_EQ(p.left.type(), CV_8UC1);
    std::vector<cv::Point2f> cl, cr;
    ASSERT_TRUE(findChessboard(p.left, o.inner_corners, &cl));
    ASSERT_TRUE(findChessboard(p.right, o.inner_corners, &cr));
    std::vector<cv::Point2f> same = cr, turned(cr.rbegin(), cr.rend());
    EXPECT_FALSE(matchBoardOrder(cl, &same)) << p.name;
    EXPECT_EQ(same, cr);
    EXPECT_TRUE(matchBoardOrder(cl, &turned)) << p.name;
    EXPECT_EQ(turned, cr);
    // Corresponding corners are then near each other (the rig's disparity is below 200 px).
    for (size_t k = 0; k < cl.size(); ++k) EXPECT_LT(cv::norm(cl[k] - turned[k]), 200.0);
  }
  std::vector<cv::Point2f> none, one{{1, 2}};
  EXPECT_FALSE(matchBoardOrder(none, &one));
  EXPECT_EQ(one.size(), 1u);
}

TEST(ChessboardCalibration, BadInput) {
  const SyntheticRig rig;
  ChessboardOptions o;
  o.square_m = kSquare;
  std::vector<ChessboardPair> few(rig.pairs.begin(), rig.pairs.begin() + 2);
  const cv::Mat blank(480, 640, CV_8U, cv::Scalar(128));
  few.push_back({"blank", blank, blank});
  try {
    calibrateChessboard(few, o);
    FAIL() << "calibrated from 2 boards";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadArgument);
    EXPECT_NE(std::string(e.what()).find("only 2 of 3"), std::string::npos) << e.what();
  }
  // The wrong board size asked for: the error says which board the images hold.
  ChessboardOptions wrong = o;
  wrong.inner_corners = {7, 5};
  try {
    calibrateChessboard(rig.pairs, wrong);
    FAIL() << "calibrated with the wrong board";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadArgument);
    EXPECT_NE(std::string(e.what()).find("the images hold a board of 9x6 inner corners"), std::string::npos)
        << e.what();
  }
  // No board at all: no hint.
  const std::vector<ChessboardPair> blanks = {{"a", blank, blank}, {"b", blank, blank}, {"c", blank, blank}};
  try {
    calibrateChessboard(blanks, o);
    FAIL() << "calibrated from blank images";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find("the images hold"), std::string::npos) << e.what();
  }
  std::vector<ChessboardPair> sizes = rig.pairs;
  cv::resize(sizes[3].left, sizes[3].left, {320, 240});
  EXPECT_THROW(calibrateChessboard(sizes, o), Error);
  sizes = rig.pairs;
  cv::resize(sizes[3].left, sizes[3].left, {320, 240});
  cv::resize(sizes[3].right, sizes[3].right, {320, 240});
  EXPECT_THROW(calibrateChessboard(sizes, o), Error);  // differs from the first pair
  std::vector<ChessboardPair> empty = rig.pairs;
  empty[0].right = cv::Mat();
  EXPECT_THROW(calibrateChessboard(empty, o), Error);
  ChessboardOptions square = o;
  square.inner_corners = {6, 6};
  EXPECT_THROW(calibrateChessboard(rig.pairs, square), Error);
  ChessboardOptions size0 = o;
  size0.square_m = 0;
  EXPECT_THROW(calibrateChessboard(rig.pairs, size0), Error);
  cv::Matx44d shear = cv::Matx44d::eye();
  shear(0, 1) = 0.1;
  try {
    calibrateChessboard(rig.pairs, o, shear);
    FAIL() << "accepted a non-rigid pose";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadCalibration);
  }
}

TEST(ChessboardCalibration, RigidTransformFile) {
  const rovis::test::TempDir temp("T");
  const fs::path& dir = temp.path();
  cv::Matx44d T = cv::Matx44d::eye();
  T(0, 3) = 0.5;
  {
    cv::FileStorage fs((dir / "t.yml").string(), cv::FileStorage::WRITE);
    fs << "world_from_left" << cv::Mat(T);
    fs << "not_rigid" << cv::Mat(cv::Matx44d::eye() * 2.0);
    fs << "small" << cv::Mat(cv::Matx33d::eye());
  }
  EXPECT_LT(cv::norm(loadRigidTransform((dir / "t.yml").string(), "world_from_left") - T), 1e-12);
  EXPECT_THROW(loadRigidTransform((dir / "t.yml").string(), "not_rigid"), Error);
  EXPECT_THROW(loadRigidTransform((dir / "t.yml").string(), "small"), Error);
  EXPECT_THROW(loadRigidTransform((dir / "t.yml").string(), "missing"), Error);
  EXPECT_THROW(loadRigidTransform((dir / "none.yml").string(), "world_from_left"), Error);
  std::ofstream(dir / "junk.yml") << "{{{ not yaml";
  EXPECT_THROW(loadRigidTransform((dir / "junk.yml").string(), "world_from_left"), Error);
}

// OpenCV's stereo sample (13 pairs, 640x480, 9x6, 25 mm as in OpenCV's own run): all pairs
// used, the published intrinsics (left_intrinsics.yml: fx = fy = 535.92, cx 342.28, cy 235.57)
// and baseline (about 3.34 squares).
TEST(ChessboardCalibration, OpenCvStereoSample) {
  const std::vector<ChessboardPair> pairs = test::openCvStereoSample();
  if (pairs.empty()) GTEST_SKIP() << "shared test data not found at " << test::openCvStereoSampleDir();
  ChessboardOptions o;  // 9x6, 25 mm
  o.fix_aspect_ratio = true;
  const ChessboardCalibration c = calibrateChessboard(pairs, o);
  EXPECT_EQ(c.used.size(), 13u);
  EXPECT_TRUE(c.reordered.empty());
  EXPECT_TRUE(c.dropped.empty());
  EXPECT_LT(c.rms_left_px, 0.5);
  EXPECT_LT(c.rms_stereo_px, 0.7);
  EXPECT_LT(c.mean_epipolar_px, 0.5);
  EXPECT_NEAR(c.baseline_m / 0.025, 3.34, 0.1);
  const cv::Matx33d& K = c.calib.lens_L->K;
  EXPECT_NEAR(K(0, 0), 535.92, 0.01 * 535.92);
  EXPECT_NEAR(K(0, 2), 342.28, 5);
  EXPECT_NEAR(K(1, 2), 235.57, 5);
}

}  // namespace
}  // namespace rovis::camera
