// The simulated pan-tilt stereo rig against hand-computed geometry.
#include <gtest/gtest.h>

#include <cmath>

#include "camera/stereo_calibration.h"
#include "common/error.h"
#include "sim/desk_scene.h"

namespace rovis::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
using camera::StereoCalibration;

cv::Vec3d leftCentreByHand(const RigOptions& rig) {
  // The head's left (+Y) axis after the pan; the tilt about that axis does not move it.
  const double p = rig.pan_deg * kDeg;
  return rig.head_position + cv::Vec3d(-std::sin(p), std::cos(p), 0) * (0.5 * rig.baseline_m);
}

cv::Vec3d forwardByHand(const RigOptions& rig) {
  const double p = rig.pan_deg * kDeg, t = rig.tilt_deg * kDeg;  // t < 0 looks down
  return {std::cos(t) * std::cos(p), std::cos(t) * std::sin(p), std::sin(t)};
}

TEST(SimRig, PointOnTheOpticalAxisLandsOnThePrincipalPoint) {
  for (double pan : {0.0, 25.0, -40.0}) {
    RigOptions rig;
    rig.pan_deg = pan;
    const StereoCalibration c = rigCalibration(rig);
    const cv::Vec3d X = leftCentreByHand(rig) + 1.3 * forwardByHand(rig);
    const cv::Point2d p = StereoCalibration::project(c.P_L, X);
    EXPECT_NEAR(p.x, 511.5, 1e-9) << "pan " << pan;
    EXPECT_NEAR(p.y, 383.5, 1e-9) << "pan " << pan;
  }
}

TEST(SimRig, ImageAxesPointRightAndDown) {
  RigOptions rig;  // pan 0, tilt -50
  const StereoCalibration c = rigCalibration(rig);
  const cv::Vec3d C = leftCentreByHand(rig), f = forwardByHand(rig);
  const cv::Vec3d up(std::sin(50 * kDeg), 0, std::cos(50 * kDeg));  // the camera's -y axis
  // 0.1 m to the robot's left (+Y) at 1 m depth: 82 px to the image left.
  cv::Point2d p = StereoCalibration::project(c.P_L, C + f + cv::Vec3d(0, 0.1, 0));
  EXPECT_NEAR(p.x, 511.5 - 82.0, 1e-9);
  EXPECT_NEAR(p.y, 383.5, 1e-9);
  p = StereoCalibration::project(c.P_L, C + f + 0.1 * up);
  EXPECT_NEAR(p.x, 511.5, 1e-9);
  EXPECT_NEAR(p.y, 383.5 - 82.0, 1e-9);
}

TEST(SimRig, BaselineAndCameraPlacement) {
  RigOptions rig;
  rig.baseline_m = 0.12;
  rig.pan_deg = 15;
  const StereoCalibration c = rigCalibration(rig);
  EXPECT_NO_THROW(c.check());
  const cv::Vec3d CL = StereoCalibration::cameraCentre(c.P_L);
  const cv::Vec3d CR = StereoCalibration::cameraCentre(c.P_R);
  EXPECT_NEAR(cv::norm(CL - CR), 0.12, 1e-9);
  const cv::Vec3d hand = leftCentreByHand(rig);
  EXPECT_NEAR(cv::norm(CL - hand), 0.0, 1e-9);
  EXPECT_NEAR(cv::norm(0.5 * (CL + CR) - rig.head_position), 0.0, 1e-9);
  // Right camera on the optical axis of its own centre also hits the principal point, and a
  // point in front shows positive disparity x_L - x_R = f b / Z.
  const cv::Vec3d X = CR + 2.0 * forwardByHand(rig);
  const cv::Point2d pr = StereoCalibration::project(c.P_R, X);
  const cv::Point2d pl = StereoCalibration::project(c.P_L, X);
  EXPECT_NEAR(pr.x, 511.5, 1e-9);
  EXPECT_NEAR(pl.x - pr.x, 820.0 * 0.12 / 2.0, 1e-9);
  EXPECT_NEAR(pl.y, pr.y, 1e-9);
  EXPECT_EQ(c.image_size, cv::Size(1024, 768));
  EXPECT_FALSE(c.lens_L.has_value());
}

TEST(SimRig, DistortionWritesTheLens) {
  RigOptions rig;
  rig.k1 = -0.08;
  const StereoCalibration c = rigCalibration(rig);
  ASSERT_TRUE(c.lens_L.has_value());
  ASSERT_TRUE(c.lens_R.has_value());
  EXPECT_DOUBLE_EQ(c.lens_L->D.at<double>(0, 0), -0.08);
  EXPECT_DOUBLE_EQ(c.lens_R->K(0, 0), 820.0);
  EXPECT_DOUBLE_EQ(c.lens_R->K(1, 2), 383.5);
  EXPECT_NO_THROW(c.check());
}

TEST(SimRig, CheckRejectsBadOptions) {
  auto expectBad = [](RigOptions rig) {
    try {
      rig.check();
      ADD_FAILURE() << "no exception";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kBadArgument);
      EXPECT_NE(std::string(e.what()).find("RigOptions"), std::string::npos);
    }
  };
  RigOptions r;
  r.focal_px = 0;
  expectBad(r);
  r = {};
  r.baseline_m = -0.1;
  expectBad(r);
  r = {};
  r.image_size = {0, 768};
  expectBad(r);
  r = {};
  r.k1 = 2.0;
  expectBad(r);
  r = {};
  r.tilt_deg = std::nan("");
  expectBad(r);
  EXPECT_THROW(rigCalibration(r), Error);
}

TEST(SimRig, DeskGeometryInTheMarkerFrame) {
  const roi::DeskGeometry g = deskGeometry(DeskLayout{});
  const cv::Point2d expected[4] = {{-0.03, -0.41}, {0.87, -0.41}, {0.87, 0.19}, {-0.03, 0.19}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(g.desk_corners_uv[i].x, expected[i].x, 1e-12) << i;
    EXPECT_NEAR(g.desk_corners_uv[i].y, expected[i].y, 1e-12) << i;
  }
  EXPECT_EQ(g.marker_id, 0);
  EXPECT_DOUBLE_EQ(g.marker_size_m, 0.08);
  DeskLayout bad;
  bad.marker_centre = {0.2, 0.0};  // off the desk
  EXPECT_THROW(deskGeometry(bad), Error);
}

}  // namespace
}  // namespace rovis::sim
