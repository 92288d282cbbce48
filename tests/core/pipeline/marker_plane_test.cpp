#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "eval/scene_evaluation.h"
#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"
#include "../../support/desk_scenes.h"

namespace rovis::pipeline {
namespace {

// Angle of a plane's normal from the simulated desk's (world Z), degrees.
double tiltDeg(const stereo::Plane& p) {
  return std::acos(std::min(1.0, std::abs(p.n[2]) / cv::norm(p.n))) * 180.0 / CV_PI;
}

// The desk plane from the marker, over an over-exposed desk (900 lx with the camera set for
// 500 lx): the marker's four corners lie 0.6-0.8 px inside its true corners there, by different
// amounts in the two views, which tilts the plane through them by about a degree (6 mm of
// height at the desk's centre); the plane that correlates the marker's whole interior between
// the views, which the chain takes for an over-exposed marker, stays within a few tenths.
TEST(MarkerPlane, AnOverExposedMarkersInteriorGivesTheDeskPlaneWhereItsCornersTiltIt) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  ChainOptions corners_only;
  corners_only.correlate_marker_clipped = 2;  // never
  double tilt_corr = 0, tilt_corners = 0, height_corr = 0, height_corners = 0;
  int found_corr = 0, found_corners = 0;
  const int n = 4;
  for (int seed = 1; seed <= n; ++seed) {
    const auto r = test::renderDesk(seed, true, 900);
    const StereoResult a = recognizeStereo(r.left, r.right, calib, std::nullopt, {});
    const StereoResult b = recognizeStereo(r.left, r.right, calib, std::nullopt, corners_only);
    ASSERT_EQ(a.desk_source, DeskSource::kMarker) << seed;
    ASSERT_TRUE(a.desk_plane && b.desk_plane) << seed;
    EXPECT_LT(tiltDeg(*a.desk_plane), 0.5) << "scene " << seed;
    const cv::Vec3d centre(0.7, -0.1, 0.0);  // the desk's middle, on the true desk top (Z = 0)
    EXPECT_LT(std::abs(a.desk_plane->signedDistance(centre)), 0.003) << "scene " << seed;
    tilt_corr += tiltDeg(*a.desk_plane) / n;
    tilt_corners += tiltDeg(*b.desk_plane) / n;
    height_corr += std::abs(a.desk_plane->signedDistance(centre)) / n;
    height_corners += std::abs(b.desk_plane->signedDistance(centre)) / n;
    found_corr += eval::scoreScene(r.truth, a.books).found;
    found_corners += eval::scoreScene(r.truth, b.books).found;
  }
  // The corners alone: what the correlation mends (so that this test can tell the two apart).
  EXPECT_GT(tilt_corners, 2 * tilt_corr);
  EXPECT_GT(height_corners, 2 * height_corr);
  // Heights decide which outlines are books (side faces, the desk test): no book is lost by it.
  EXPECT_GE(found_corr, found_corners);
}

// At the light the camera is set for nothing of the marker is clipped: the plane is the one
// through its corners, unless the correlation is asked for always.
TEST(MarkerPlane, AMarkerNotOverExposedKeepsItsCornersPlane) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const auto r = test::renderDesk(2, true, 500);
  ChainOptions corners_only, always;
  corners_only.correlate_marker_clipped = 2;
  always.correlate_marker_plane = true;
  const StereoResult a = recognizeStereo(r.left, r.right, calib, std::nullopt, {});
  const StereoResult b = recognizeStereo(r.left, r.right, calib, std::nullopt, corners_only);
  const StereoResult c = recognizeStereo(r.left, r.right, calib, std::nullopt, always);
  ASSERT_TRUE(a.desk_plane && b.desk_plane && c.desk_plane);
  EXPECT_EQ(a.desk_plane->n, b.desk_plane->n);
  EXPECT_EQ(a.desk_plane->d, b.desk_plane->d);
  EXPECT_LT(c.desk_plane->n.dot(b.desk_plane->n), 1.0 - 1e-12);  // the correlation moves it
  ChainOptions bad;
  bad.correlate_marker_clipped = -0.1;
  EXPECT_THROW(bad.check(), Error);
}

}  // namespace
}  // namespace rovis::pipeline
