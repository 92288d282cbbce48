#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "roi/stereo_desk.h"
#include "segmentation/boundary_segmentation.h"
#include "sim/desk_scene.h"
#include "../../support/desk_scenes.h"
#include "../../support/synthetic.h"

namespace rovis::roi {
namespace {

struct Pair {
  cv::Mat left, right;  // grey
  sim::StereoRender render;
};

Pair markerless(int seed, double lux = 500) {
  Pair p;
  p.render = test::renderDesk(seed, false, lux);
  p.left = segmentation::toGrey(p.render.left);
  p.right = segmentation::toGrey(p.render.right);
  return p;
}

// The simulated desk top is the plane Z = 0 (world = robot base, Z up).
void expectDeskPlane(const StereoDesk& d, double max_deg, double max_mm, const std::string& what) {
  const double tilt = std::acos(std::min(1.0, std::abs(d.n[2]))) * 180 / CV_PI;
  EXPECT_LT(tilt, max_deg) << what;
  EXPECT_GT(d.n[2], 0) << what << ": the normal points to the camera (up)";
  // Height of the plane above Z = 0 at the desk's centre (0.7, 0).
  const double z_mm = (d.d - d.n[0] * 0.7) / d.n[2] * 1000;
  EXPECT_LT(std::abs(z_mm), max_mm) << what;
  EXPECT_NEAR(cv::norm(d.e1), 1, 1e-9);
  EXPECT_NEAR(d.e1.dot(d.n), 0, 1e-9);
  EXPECT_NEAR(d.e1.cross(d.e2).dot(d.n), 1, 1e-9);
}

TEST(StereoDesk, FindsTheDeskPlaneAndEveryBookInsideItsRoi) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  // Scene 1: the floor holds more matched points than the desk (the nearest plane wins);
  // 26 and 57: a large book's top is nearer than the desk (a plane with a parallel one under
  // it is a top); 61: the desk's front face is nearer still (level planes first).
  for (int seed : {1, 2, 26, 57, 61}) {
    const Pair p = markerless(seed);
    const StereoDesk d = deskFromStereo(p.left, p.right, calib);
    expectDeskPlane(d, 2.0, 6.0, "scene " + std::to_string(seed));
    EXPECT_GT(d.plane_points, 2000);
    EXPECT_LT(d.rms_m, 0.01);
    for (const bool left : {true, false}) {
      const ImageRoi roi = stereoDeskRoi(d, calib, left, 12.0);
      ASSERT_TRUE(roi.image_from_desk.has_value());
      for (const auto& b : p.render.truth.books) {
        if ((left ? b.in_image_left : b.in_image_right) < 1) continue;
        for (const auto& c : left ? b.corners_left : b.corners_right)
          EXPECT_TRUE(roi.contains(c)) << "scene " << seed << (left ? " left " : " right ") << c;
      }
    }
  }
}

// A calibration whose world is the left camera's frame (P_L = K [I | 0]: a chessboard calibration
// without the rig's pose in the robot base) does not say where up is; the desk is looked at from
// above (tilt -50 here) and is found as with the robot base: the same plane, moved into the
// camera's frame.
TEST(StereoDesk, AWorldThatIsTheCamerasFrameStillFindsTheDesk) {
  const camera::StereoCalibration robot = sim::rigCalibration(sim::RigOptions());
  cv::Matx44d T;  // world_from_left: X_world = R^T X_cam + centre
  const camera::StereoCalibration cam = robot.inLeftCameraFrame(&T);
  const cv::Matx33d Rt = T.get_minor<3, 3>(0, 0);
  const cv::Matx33d Rw = Rt.t();
  const cv::Vec3d centre(T(0, 3), T(1, 3), T(2, 3));
  EXPECT_LT(cv::norm(centre - camera::StereoCalibration::cameraCentre(robot.P_L)), 1e-9);
  ASSERT_TRUE(camera::StereoCalibration::isCameraFrame(cam.P_L));
  ASSERT_FALSE(camera::StereoCalibration::isCameraFrame(robot.P_L));
  for (int seed : {1, 2}) {
    const Pair p = markerless(seed);
    const StereoDesk d = deskFromStereo(p.left, p.right, cam);
    const StereoDesk w = deskFromStereo(p.left, p.right, robot);
    // The robot-base plane n . X = d in the camera's frame: n_c = R n, d_c = d - n . centre.
    const cv::Vec3d n_c = Rw * w.n;
    EXPECT_GT(d.n.dot(n_c), std::cos(0.2 * CV_PI / 180)) << "scene " << seed;
    EXPECT_NEAR(d.d, w.d - w.n.dot(centre), 0.002) << "scene " << seed;
    EXPECT_NEAR(d.plane_points, w.plane_points, 0.02 * w.plane_points) << "scene " << seed;
  }
}

TEST(StereoDesk, LevelIsAskedOfTheRobotBaseOrOfACameraLookingDown) {
  const double deg = CV_PI / 180;
  const cv::Vec3d to_camera(0, 0, -1);  // camera frame: the camera in front of the plane
  // Robot base: the angle to Z, either sign.
  EXPECT_NEAR(levelAngle({0, 0, 1}, {0, 0, 1}, false), 0, 1e-12);
  EXPECT_NEAR(levelAngle({0, 0, -1}, {0, 0, 1}, false), 0, 1e-12);
  EXPECT_NEAR(levelAngle({1, 0, 0}, {0, 0, 1}, false), 90 * deg, 1e-12);
  // Camera frame: up for a camera looking level (0, -1, 0), straight down (0, 0, -1), or
  // anything between is level; roll is not.
  EXPECT_NEAR(levelAngle({0, -1, 0}, {0, -1, 0}, true), 0, 1e-12);
  EXPECT_NEAR(levelAngle({0, 0, -1}, to_camera, true), 0, 1e-12);
  EXPECT_NEAR(levelAngle({0, -std::cos(50 * deg), -std::sin(50 * deg)}, to_camera, true), 0, 1e-12);
  EXPECT_NEAR(levelAngle({0, 2 * std::cos(50 * deg), 2 * std::sin(50 * deg)}, to_camera, true), 0,
              1e-12);  // oriented towards the camera, any length
  EXPECT_NEAR(levelAngle({std::sin(20 * deg), -std::cos(20 * deg), 0}, {0, -1, 0}, true), 20 * deg,
              1e-9);
  EXPECT_NEAR(levelAngle({1, 0, 0}, {1, 0, 0}, true), 90 * deg, 1e-12);  // a wall to the side
  // The ceiling (its normal towards the camera points down in the image) at no pitch.
  EXPECT_NEAR(levelAngle({0, 1, 0}, {0, 1, 0}, true), 90 * deg, 1e-12);
  // Beyond the quarter: a plane tilted back past the line of sight is measured from it.
  EXPECT_NEAR(levelAngle({0, std::sin(10 * deg), -std::cos(10 * deg)}, to_camera, true), 10 * deg,
              1e-9);
}

// A wider lens (f = 650 px at 1024: the desk fills 19-21 % of the image) still finds the desk:
// the region's size is judged as a solid angle and an area on the plane, not as a share of
// the image (which refused every such desk). The plane is measured less well there (about 2.3
// degrees; README).
TEST(StereoDesk, AWiderLensSeesTheDeskSmallerAndStillFindsIt) {
  sim::RigOptions wide;
  wide.focal_px = 650;
  const camera::StereoCalibration calib = sim::rigCalibration(wide);
  for (int seed : {1, 2, 3}) {
    sim::Scene scene = sim::generateScene(static_cast<uint64_t>(seed));
    scene.desk.draw_marker = false;
    const sim::StereoRender r = sim::renderStereo(scene, wide, {}, {}, static_cast<uint64_t>(seed));
    const StereoDesk d = deskFromStereo(segmentation::toGrey(r.left), segmentation::toGrey(r.right), calib);
    expectDeskPlane(d, 3.5, 10.0, "scene " + std::to_string(seed));
  }
  StereoDeskOptions o;
  o.min_region_solid_angle_sr = -1;
  EXPECT_THROW(o.check(), Error);
}

TEST(StereoDesk, TheHomographyMeasuresRightAnglesOnBookTops) {
  // A book's top is parallel to the desk: through the plane's homography its corners make
  // right angles, where the image shows them skewed by the perspective.
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const Pair p = markerless(2);
  const StereoDesk d = deskFromStereo(p.left, p.right, calib);
  const cv::Matx33d H_inv = d.imageFromPlane(calib.P_L).inv();
  auto toPlane = [&](const cv::Point2d& x) {
    const cv::Vec3d h = H_inv * cv::Vec3d(x.x, x.y, 1);
    return cv::Point2d(h[0] / h[2], h[1] / h[2]);
  };
  double worst_plane = 0, worst_image = 0;
  for (const auto& b : p.render.truth.books)
    for (int k = 0; k < 4; ++k) {
      auto angle = [&](const cv::Point2d& a, const cv::Point2d& o, const cv::Point2d& c) {
        const cv::Point2d u = a - o, v = c - o;
        return std::abs(std::acos(u.dot(v) / (cv::norm(u) * cv::norm(v))) * 180 / CV_PI - 90);
      };
      const auto& q = b.corners_left;
      worst_image = std::max(worst_image, angle(q[(k + 3) % 4], q[k], q[(k + 1) % 4]));
      worst_plane = std::max(worst_plane, angle(toPlane(q[(k + 3) % 4]), toPlane(q[k]),
                                                toPlane(q[(k + 1) % 4])));
    }
  EXPECT_GT(worst_image, 5.0);  // the case is not trivial
  EXPECT_LT(worst_plane, 1.5);
}

TEST(StereoDesk, DimLightStillGivesThePlane) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const Pair p = markerless(3, 30);
  expectDeskPlane(deskFromStereo(p.left, p.right, calib), 2.5, 8.0, "30 lx");
}

void expectNoDesk(const cv::Mat& l, const cv::Mat& r, const camera::StereoCalibration& calib,
                  const std::string& fragment) {
  try {
    deskFromStereo(l, r, calib);
    FAIL() << "a desk was found; expected: " << fragment;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotFound);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(StereoDesk, WhatIsNoDeskIsSaid) {
  // The head tilted up to the wall: no level plane in view.
  sim::RigOptions up;
  up.tilt_deg = 15;
  const camera::StereoCalibration calib_up = sim::rigCalibration(up);
  sim::Scene scene = sim::generateScene(4);
  const sim::StereoRender wall = sim::renderStereo(scene, up, {}, {}, 4);
  expectNoDesk(segmentation::toGrey(wall.left), segmentation::toGrey(wall.right), calib_up,
               "no level plane");
  // A large book on a desk without any texture: its top is the only level plane matched.
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const Corners3 top = {cv::Vec3d(0.60, 0.14, 0.03), cv::Vec3d(0.60, -0.14, 0.03),
                        cv::Vec3d(0.86, -0.14, 0.03), cv::Vec3d(0.86, 0.14, 0.03)};
  auto render = [&](const cv::Matx34d& P) {
    Quad q, inner;
    const cv::Vec3d c = (top[0] + top[1] + top[2] + top[3]) * 0.25;
    for (int k = 0; k < 4; ++k) {
      q[k] = camera::StereoCalibration::project(P, top[k]);
      inner[k] = camera::StereoCalibration::project(P, c + (top[k] - c) * 0.6);
    }
    return test::renderQuads(calib.image_size, 150, {{q, 50}, {inner, 90}});
  };
  expectNoDesk(render(calib.P_L), render(calib.P_R), calib, "too small for a desk");
}

TEST(StereoDesk, BadInputGivesClearErrors) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const cv::Mat flat(calib.image_size, CV_8U, cv::Scalar(128));
  try {
    deskFromStereo(flat, flat, calib);
    FAIL() << "a textureless pair gave a desk";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotFound);
    EXPECT_NE(std::string(e.what()).find("texture"), std::string::npos) << e.what();
  }
  const Pair p = markerless(1);
  cv::Mat small;
  cv::resize(p.right, small, {512, 384});
  EXPECT_THROW(deskFromStereo(p.left, small, calib), Error);
  EXPECT_THROW(deskFromStereo(cv::Mat(), p.right, calib), Error);
  EXPECT_THROW(deskFromStereo(p.render.left, p.render.right, calib), Error);  // colour
  const camera::StereoCalibration vertical = test::verticalRig(calib);
  try {
    deskFromStereo(p.left, p.right, vertical);
    FAIL() << "a vertical rig was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadCalibration) << e.what();
  }
  StereoDeskOptions bad;
  bad.block_px = 4;
  EXPECT_THROW(bad.check(), Error);
  bad = {};
  bad.max_depth_m = bad.min_depth_m;
  EXPECT_THROW(bad.check(), Error);
}

}  // namespace
}  // namespace rovis::roi
