// Real calibration sets put the world where their procedure does (often the left camera, a
// chessboard, or a hand-eye calibrated base), and scale P as it comes out. Nothing in the chain
// may assume the simulator's frame (Z up, desk at Z = 0): with P' = s P T^-1 for a rigid T and
// a scale s, the same books are found at the same pixels, and their world corners move by T.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"

namespace rovis::pipeline {
namespace {

TEST(WorldFrame, ChainDoesNotDependOnTheWorldFrameOrTheScaleOfP) {
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(0.4, -1.1, 0.7), R);  // about 77 degrees about a skew axis
  const cv::Vec3d t(0.3, -2.0, 1.5);
  cv::Matx44d T_inv = cv::Matx44d::eye();  // X = T^-1 X', X' = R X + t
  const cv::Matx33d Rt = R.t();
  const cv::Vec3d mt = -(Rt * t);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) T_inv(i, j) = Rt(i, j);
    T_inv(i, 3) = mt[i];
  }
  for (int seed : {1, 6}) {
    const sim::RigOptions rig;
    const camera::StereoCalibration calib = sim::rigCalibration(rig);
    camera::StereoCalibration moved = calib;
    moved.P_L = 1e-3 * (calib.P_L * T_inv);
    moved.P_R = -2.5 * (calib.P_R * T_inv);  // a negative scale too: same projective camera
    const sim::StereoRender r = sim::renderStereo(sim::generateScene(static_cast<uint64_t>(seed)), rig, {}, {},
                                                  static_cast<uint64_t>(seed));
    const StereoResult a = recognizeStereo(r.left, r.right, calib, std::nullopt, ChainOptions{});
    const StereoResult b = recognizeStereo(r.left, r.right, moved, std::nullopt, ChainOptions{});
    ASSERT_GE(a.books.size(), 2u) << seed;
    ASSERT_EQ(a.books.size(), b.books.size()) << seed;
    // The cover plane's compass search resolves the right corners to its final step (0.03 px),
    // and its path depends on the arithmetic: that much in disparity is 0.3 mm of depth at 1 m
    // on this rig (820 px x 0.12 m).
    const double step = ChainOptions{}.cover_plane.final_step_px;
    for (size_t k = 0; k < a.books.size(); ++k) {
      for (int i = 0; i < 4; ++i) {
        EXPECT_LT(cv::norm(a.books[k].corners_left[i] - b.books[k].corners_left[i]), 0.01) << seed;
        EXPECT_LT(cv::norm(a.books[k].corners_right[i] - b.books[k].corners_right[i]), step) << seed;
        EXPECT_LT(cv::norm(R * a.books[k].corners_world[i] + t - b.books[k].corners_world[i]), 4e-4) << seed;
      }
      ASSERT_TRUE(a.books[k].height_above_desk_m && b.books[k].height_above_desk_m);
      EXPECT_NEAR(*a.books[k].height_above_desk_m, *b.books[k].height_above_desk_m, 4e-4);
    }
    // transformWorld takes the moved world's results back: corners, frames, the desk plane.
    StereoResult back = b;
    transformWorld(&back, T_inv);
    ASSERT_TRUE(a.desk_plane && back.desk_plane) << seed;
    EXPECT_GT(a.desk_plane->n.dot(back.desk_plane->n), std::cos(0.01 * CV_PI / 180)) << seed;
    EXPECT_NEAR(a.desk_plane->d, back.desk_plane->d, 1e-4) << seed;
    for (size_t k = 0; k < a.books.size(); ++k) {
      for (int i = 0; i < 4; ++i)
        EXPECT_LT(cv::norm(a.books[k].corners_world[i] - back.books[k].corners_world[i]), 4e-4) << seed;
      EXPECT_LT(cv::norm(a.books[k].frame.origin - back.books[k].frame.origin), 4e-4) << seed;
      EXPECT_LT(angleDifferenceDeg(a.books[k].frame.psi_deg, back.books[k].frame.psi_deg), 0.1) << seed;
      EXPECT_LT(angleDifferenceDeg(a.books[k].frame.phi_deg, back.books[k].frame.phi_deg), 0.1) << seed;
    }
  }
}

}  // namespace
}  // namespace rovis::pipeline
