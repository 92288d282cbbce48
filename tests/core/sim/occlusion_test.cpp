// Occlusion truth against the geometric overlap of projected polygons.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "camera/stereo_calibration.h"
#include "sim/desk_scene.h"

namespace rovis::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

DeskObject book(cv::Point2d c, double yaw, double L, double W, double H, double base, int id) {
  DeskObject b;
  b.kind = ObjectKind::kBook;
  b.id = id;
  b.centre = c;
  b.yaw_deg = yaw;
  b.length_m = L;
  b.width_m = W;
  b.height_m = H;
  b.base_z = base;
  b.texture_seed = 1000 + id;
  b.title = "Test";
  return b;
}

std::vector<cv::Vec3d> boxCorners(const DeskObject& o, bool top_only) {
  std::vector<cv::Vec3d> out;
  const double a = o.yaw_deg * kDeg;
  for (double z : {o.base_z + o.height_m, o.base_z}) {
    for (auto [sx, sy] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}) {
      const double x = 0.5 * sx * o.length_m, y = 0.5 * sy * o.width_m;
      out.emplace_back(o.centre.x + std::cos(a) * x - std::sin(a) * y,
                       o.centre.y + std::sin(a) * x + std::cos(a) * y, z);
    }
    if (top_only) break;
  }
  return out;
}

std::vector<cv::Point2f> project(const cv::Matx34d& P, const std::vector<cv::Vec3d>& X) {
  std::vector<cv::Point2f> p;
  for (const auto& x : X) p.emplace_back(camera::StereoCalibration::project(P, x));
  return p;
}

// Fraction of the lower book's projected top face covered by the upper book's silhouette (the
// convex hull of its eight projected corners).
double expectedOcclusion(const cv::Matx34d& P, const DeskObject& lower, const DeskObject& upper) {
  std::vector<cv::Point2f> top = project(P, boxCorners(lower, true)), hull, inter;
  cv::convexHull(project(P, boxCorners(upper, false)), hull);
  std::vector<cv::Point2f> top_hull;
  cv::convexHull(top, top_hull);
  const double a = cv::intersectConvexConvex(top_hull, hull, inter, true);
  return a / cv::contourArea(top_hull);
}

TEST(SimOcclusion, BookLyingOnAnotherHidesItsGeometricOverlap) {
  const RigOptions rig;
  const auto calib = rigCalibration(rig);
  for (auto [dx, dy, yaw] :
       {std::tuple{0.09, 0.06, 30.0}, {-0.05, -0.07, 100.0}, {0.0, 0.0, 0.0}}) {
    Scene s;
    s.objects.push_back(book({0.72, -0.05}, 10, 0.30, 0.21, 0.04, 0.0, 0));
    s.objects.push_back(book({0.72 + dx, -0.05 + dy}, yaw, 0.19, 0.13, 0.025, 0.04, 1));
    s.objects[1].rests_on = 0;
    const StereoRender r = renderStereo(s, rig, Illumination{});
    ASSERT_EQ(r.truth.books.size(), 2u);
    const double eL = expectedOcclusion(calib.P_L, s.objects[0], s.objects[1]);
    const double eR = expectedOcclusion(calib.P_R, s.objects[0], s.objects[1]);
    EXPECT_GT(eL, 0.1);
    EXPECT_NEAR(r.truth.books[0].occluded_left, eL, 0.02) << dx << " " << dy;
    EXPECT_NEAR(r.truth.books[0].occluded_right, eR, 0.02) << dx << " " << dy;
    EXPECT_LT(r.truth.books[1].occluded_left, 0.002);
    EXPECT_LT(r.truth.books[1].occluded_right, 0.002);
    EXPECT_TRUE(r.truth.books[1].stacked);
    EXPECT_FALSE(r.truth.books[0].stacked);
  }
}

TEST(SimOcclusion, MugInFrontOfABookAndBooksOutOfView) {
  Scene s;
  s.objects.push_back(book({0.75, 0.0}, 0, 0.25, 0.18, 0.03, 0.0, 0));
  DeskObject mug;
  mug.kind = ObjectKind::kMug;
  mug.centre = {0.58, 0.0};  // between the camera and the book
  mug.yaw_deg = 180;         // handle towards the robot
  mug.length_m = mug.width_m = 0.08;
  mug.height_m = 0.095;
  s.objects.push_back(mug);
  RigOptions rig;
  const StereoRender r = renderStereo(s, rig, Illumination{});
  EXPECT_GT(r.truth.books[0].occluded_left, 0.01);
  EXPECT_LT(r.truth.books[0].occluded_left, 0.3);
  EXPECT_EQ(r.truth.clutter_count, 1);
  // Panned away (without the mug): the book leaves the image; out of view is not occlusion.
  s.objects.pop_back();
  rig.pan_deg = 46;
  const StereoRender far = renderStereo(s, rig, Illumination{});
  EXPECT_LT(far.truth.books[0].in_image_left, 0.9);
  EXPECT_GT(far.truth.books[0].in_image_left, 0.1);
  EXPECT_GT(far.truth.books[0].in_image_right, far.truth.books[0].in_image_left);
  EXPECT_LT(far.truth.books[0].occluded_left, 0.002);
}

}  // namespace
}  // namespace rovis::sim
