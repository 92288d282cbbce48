#include <gtest/gtest.h>

#include <random>

#include <opencv2/calib3d.hpp>

#include "camera/stereo_calibration.h"
#include "camera/triangulation.h"

namespace rovis::camera {
namespace {

// OpenCV's own triangulation accuracy case (calib3d tests of triangulatePoints). The two
// observations disagree by 1 px in y, so no point fits exactly: the published answer
// X = (0, -5, 25/3) reprojects exactly except for that pixel, and a least-squares DLT lands
// 0.017 from it in y. We also agree with OpenCV's cv::triangulatePoints on the same data.
// The cache gives triangulate()'s results bit for bit, for new and for repeated corner pairs.
TEST(Triangulation, CacheGivesTheSameResults) {
  const cv::Matx34d P1(250, 0, 200, 0, 0, 250, 150, 0, 0, 0, 1, 0);
  const cv::Matx34d P2(250, 0, 200, -250, 0, 250, 150, 0, 0, 0, 1, 0);
  TriangulationCache cache(P1, P2);
  const std::vector<std::pair<cv::Point2d, cv::Point2d>> pairs = {
      {{200, 0}, {170, 1}}, {{210.5, 40.25}, {180.5, 40.0}}, {{200, 0}, {170, 1}}, {{100, 90}, {60, 90.5}}};
  for (int round = 0; round < 2; ++round)
    for (const auto& [l, r] : pairs) {
      const Triangulated a = triangulate(P1, P2, l, r);
      const Triangulated& b = cache(l, r);
      for (int i = 0; i < 3; ++i) EXPECT_EQ(a.X[i], b.X[i]);
      EXPECT_EQ(a.reprojection_px, b.reprojection_px);
      EXPECT_EQ(a.in_front, b.in_front);
    }
  // The same left pixel with another right pixel is another point.
  EXPECT_NE(cache({200, 0}, {170, 1}).X[2], cache({200, 0}, {160, 1}).X[2]);
}

TEST(Triangulation, PublishedOpenCvCase) {
  const cv::Matx34d P1(250, 0, 200, 0, 0, 250, 150, 0, 0, 0, 1, 0);
  const cv::Matx34d P2(250, 0, 200, -250, 0, 250, 150, 0, 0, 0, 1, 0);
  const Triangulated t = triangulate(P1, P2, {200, 0}, {170, 1});
  EXPECT_NEAR(t.X[0], 0.0, 0.02);
  EXPECT_NEAR(t.X[1], -5.0, 0.02);
  EXPECT_NEAR(t.X[2], 25.0 / 3.0, 0.02);
  cv::Mat ref;
  cv::triangulatePoints(cv::Mat(P1), cv::Mat(P2), cv::Mat(cv::Vec2d(200, 0)),
                        cv::Mat(cv::Vec2d(170, 1)), ref);
  ref /= ref.at<double>(3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(t.X[i], ref.at<double>(i), 1e-4);
  EXPECT_TRUE(t.in_front);
}

cv::Matx34d makeP(const cv::Matx33d& K, const cv::Matx33d& R, const cv::Vec3d& C) {
  const cv::Vec3d t = -(R * C);
  cv::Matx34d Rt(R(0, 0), R(0, 1), R(0, 2), t[0], R(1, 0), R(1, 1), R(1, 2), t[1], R(2, 0),
                 R(2, 1), R(2, 2), t[2]);
  return K * Rt;
}

TEST(Triangulation, ExactOnNoiseFreeProjections) {
  const cv::Matx33d K(800, 0, 512, 0, 800, 384, 0, 0, 1);
  const cv::Matx33d R = cv::Matx33d::eye();
  const cv::Matx34d PL = makeP(K, R, {0, 0, 0}), PR = makeP(K, R, {0.12, 0, 0});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3), z(0.6, 1.5);
  for (int i = 0; i < 100; ++i) {
    const cv::Vec3d X(u(rng), u(rng), z(rng));
    const auto t = triangulate(PL, PR, StereoCalibration::project(PL, X), StereoCalibration::project(PR, X));
    EXPECT_LT(cv::norm(t.X - X), 1e-9);
    EXPECT_LT(t.reprojection_px, 1e-6);
    EXPECT_TRUE(t.in_front);
  }
}

TEST(Triangulation, PointBehindCamerasIsFlagged) {
  const cv::Matx33d K(800, 0, 512, 0, 800, 384, 0, 0, 1);
  const cv::Matx34d PL = makeP(K, cv::Matx33d::eye(), {0, 0, 0});
  const cv::Matx34d PR = makeP(K, cv::Matx33d::eye(), {0.12, 0, 0});
  const cv::Vec3d X(0.1, 0.05, -1.0);
  const auto t = triangulate(PL, PR, StereoCalibration::project(PL, X), StereoCalibration::project(PR, X));
  EXPECT_FALSE(t.in_front);
  EXPECT_LT(depth(PL, X), 0);
}

TEST(Triangulation, DepthIsScaleInvariant) {
  const cv::Matx33d K(800, 0, 512, 0, 800, 384, 0, 0, 1);
  const cv::Matx34d P = makeP(K, cv::Matx33d::eye(), {0, 0, 0});
  EXPECT_NEAR(depth(P, {0.1, 0.2, 2.0}), 2.0, 1e-12);
  EXPECT_NEAR(depth(P * -3.0, {0.1, 0.2, 2.0}), 2.0, 1e-12);
}

TEST(Calibration, FundamentalSatisfiesEpipolarConstraint) {
  const cv::Matx33d K(700, 0, 320, 0, 700, 240, 0, 0, 1);
  const double a = 0.1;
  const cv::Matx33d R(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
  StereoCalibration c;
  c.P_L = makeP(K, cv::Matx33d::eye(), {0, 0, 0});
  c.P_R = makeP(K, R, {0.2, 0.01, 0.0});
  c.image_size = {640, 480};
  const cv::Matx33d F = c.fundamental();
  for (const cv::Vec3d& X : {cv::Vec3d(0.1, 0.1, 1.0), cv::Vec3d(-0.2, 0.05, 2.0), cv::Vec3d(0, 0, 3)}) {
    const cv::Point2d l = StereoCalibration::project(c.P_L, X), r = StereoCalibration::project(c.P_R, X);
    const double e = cv::Vec3d(r.x, r.y, 1).dot(F * cv::Vec3d(l.x, l.y, 1));
    EXPECT_NEAR(e, 0.0, 1e-9);
  }
  EXPECT_NEAR(cv::norm(StereoCalibration::cameraCentre(c.P_R) - cv::Vec3d(0.2, 0.01, 0)), 0, 1e-9);
}

}  // namespace
}  // namespace rovis::camera
