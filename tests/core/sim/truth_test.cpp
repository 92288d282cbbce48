// Ground truth of a rendered pair: consistent with the calibration and with the scene.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>

#include "camera/stereo_calibration.h"
#include "common/object_frame.h"
#include "common/quad.h"
#include "sim/desk_scene.h"

namespace rovis::sim {
namespace {

using camera::StereoCalibration;

TEST(SimTruth, CornersAreProjectionsOfTheWorldCorners) {
  RigOptions rig;
  const StereoCalibration calib = rigCalibration(rig);
  int n_books = 0;
  for (uint64_t seed : {3u, 8u}) {
    const Scene scene = generateScene(seed);
    CameraSettings cs;
    cs.supersampling = 1;  // truth does not depend on it; keeps the test fast
    const StereoRender r = renderStereo(scene, rig, Illumination{}, cs);
    const SceneTruth& t = r.truth;
    EXPECT_EQ(t.seed, seed);
    EXPECT_DOUBLE_EQ(t.lux, 500.0);
    int n_scene_books = 0;
    for (const auto& o : scene.objects) n_scene_books += o.kind == ObjectKind::kBook;
    ASSERT_EQ(static_cast<int>(t.books.size()), n_scene_books);
    EXPECT_EQ(t.clutter_count, static_cast<int>(scene.objects.size()) - n_scene_books);
    for (const BookTruth& b : t.books) {
      ++n_books;
      const DeskObject& o = scene.objects[b.id];
      for (int k = 0; k < 4; ++k) {
        const cv::Point2d pl = StereoCalibration::project(calib.P_L, b.corners_world[k]);
        const cv::Point2d pr = StereoCalibration::project(calib.P_R, b.corners_world[k]);
        EXPECT_NEAR(cv::norm(pl - b.corners_left[k]), 0.0, 1e-9);
        EXPECT_NEAR(cv::norm(pr - b.corners_right[k]), 0.0, 1e-9);
        EXPECT_NEAR(b.corners_world[k][2], o.base_z + o.height_m, 1e-12);
        EXPECT_GE(b.corners_world[k][0], scene.desk.x_near);
        EXPECT_LE(b.corners_world[k][0], scene.desk.x_far);
        EXPECT_GE(b.corners_world[k][1], scene.desk.y_right);
        EXPECT_LE(b.corners_world[k][1], scene.desk.y_left);
      }
      // The paper's order: top-left first, clockwise on screen.
      const Quad ordered = orderTopLeftClockwise(b.corners_left);
      for (int k = 0; k < 4; ++k) EXPECT_EQ(ordered[k], b.corners_left[k]);
      EXPECT_GT(signedArea(b.corners_left), 0.0);
      // Side lengths match the book's footprint.
      const double s01 = cv::norm(b.corners_world[1] - b.corners_world[0]);
      const double s12 = cv::norm(b.corners_world[2] - b.corners_world[1]);
      EXPECT_NEAR(std::max(s01, s12), o.length_m, 1e-9);
      EXPECT_NEAR(std::min(s01, s12), o.width_m, 1e-9);
      const ObjectFrame f = objectFrame(b.corners_world);
      EXPECT_NEAR(cv::norm(f.origin - b.centre), 0.0, 1e-12);
      EXPECT_NEAR(cv::norm(b.centre - cv::Vec3d(o.centre.x, o.centre.y, o.base_z + o.height_m)),
                  0.0, 1e-9);
      EXPECT_DOUBLE_EQ(f.psi_deg, b.yaw_deg);
      EXPECT_EQ(b.stacked, o.rests_on >= 0);
      EXPECT_DOUBLE_EQ(b.thickness_m, o.height_m);
      EXPECT_EQ(b.title, o.title);
      EXPECT_NEAR(b.in_image_left, 1.0, 0.01) << "the default view holds the whole desk";
    }
    // Marker: ArUco order, corner 0 at (cx + s/2, cy + s/2).
    const DeskLayout& d = scene.desk;
    EXPECT_NEAR(t.marker_world[0][0], d.marker_centre.x + 0.04, 1e-12);
    EXPECT_NEAR(t.marker_world[0][1], d.marker_centre.y + 0.04, 1e-12);
    EXPECT_NEAR(t.marker_world[2][0], d.marker_centre.x - 0.04, 1e-12);
    EXPECT_NEAR(t.marker_world[1][1], d.marker_centre.y - 0.04, 1e-12);
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(
          cv::norm(StereoCalibration::project(calib.P_L, t.marker_world[k]) - t.marker_left[k]),
          0.0, 1e-9);
      EXPECT_NEAR(
          cv::norm(StereoCalibration::project(calib.P_R, t.marker_world[k]) - t.marker_right[k]),
          0.0, 1e-9);
    }
    // Upright as seen from the robot: corner 0 top-left, corner 1 top-right in the image.
    EXPECT_LT(t.marker_left[0].x, t.marker_left[1].x);
    EXPECT_LT(t.marker_left[1].y, t.marker_left[2].y);
  }
  EXPECT_GT(n_books, 2);
}

TEST(SimTruth, DistortedCornersFollowTheLensModel) {
  RigOptions rig;
  rig.k1 = -0.1;
  const StereoCalibration calib = rigCalibration(rig);
  CameraSettings cs;
  cs.supersampling = 1;
  const StereoRender r = renderStereo(generateScene(5), rig, Illumination{}, cs);
  ASSERT_FALSE(r.truth.books.empty());
  const cv::Mat K(calib.lens_L->K);
  for (const BookTruth& b : r.truth.books) {
    // OpenCV's own projection with the same K and D, from the camera frame of P_L.
    const cv::Matx33d Kinv = calib.lens_L->K.inv();
    cv::Matx33d R;
    cv::Vec3d t;
    for (int i = 0; i < 3; ++i) {
      const cv::Vec3d row = Kinv * cv::Vec3d(calib.P_L(0, i), calib.P_L(1, i), calib.P_L(2, i));
      for (int j = 0; j < 3; ++j) R(j, i) = row[j];
    }
    t = Kinv * cv::Vec3d(calib.P_L(0, 3), calib.P_L(1, 3), calib.P_L(2, 3));
    std::vector<cv::Point3d> X(b.corners_world.begin(), b.corners_world.end());
    std::vector<cv::Point2d> px;
    cv::Mat rvec;
    cv::Rodrigues(cv::Mat(R), rvec);
    cv::projectPoints(X, rvec, cv::Mat(t), K, calib.lens_L->D, px);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(cv::norm(px[k] - b.corners_left[k]), 0.0, 1e-6);
    // And the calibration's undistortion brings them back onto P_L's ideal projection.
    const std::vector<cv::Point2d> ideal =
        calib.undistortLeft({b.corners_left.begin(), b.corners_left.end()});
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d p = StereoCalibration::project(calib.P_L, b.corners_world[k]);
      EXPECT_NEAR(cv::norm(ideal[k] - p), 0.0, 0.05);
    }
  }
}

}  // namespace
}  // namespace rovis::sim
