#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "roi/image_down.h"

namespace rovis::roi {
namespace {

// A camera 0.8 m above the desk (world z up, y forward), looking forward and down by `tilt_deg`
// below the horizon, f = 820 px, principal point at the centre of a 1024 x 768 image.
struct Camera {
  cv::Matx33d K, R;
  cv::Vec3d C;
  cv::Matx34d P() const {
    const cv::Vec3d t = -(R * C);
    return K * cv::Matx34d(R(0, 0), R(0, 1), R(0, 2), t[0], R(1, 0), R(1, 1), R(1, 2), t[1],
                           R(2, 0), R(2, 1), R(2, 2), t[2]);
  }
  // The desk plane z = 0, (x, y) metres -> pixels.
  cv::Matx33d deskHomography() const {
    const cv::Matx34d p = P();
    return {p(0, 0), p(0, 1), p(0, 3), p(1, 0), p(1, 1), p(1, 3), p(2, 0), p(2, 1), p(2, 3)};
  }
  cv::Point2d project(const cv::Vec3d& X) const {
    const cv::Vec4d h(X[0], X[1], X[2], 1.0);
    const cv::Vec3d x = P() * h;
    return {x[0] / x[2], x[1] / x[2]};
  }
};

Camera camera(double tilt_deg, double focal = 820) {
  const double a = tilt_deg * CV_PI / 180.0;
  const cv::Vec3d x(1, 0, 0), z(0, std::cos(a), -std::sin(a));
  const cv::Vec3d y = z.cross(x);  // image down
  Camera c;
  c.K = cv::Matx33d(focal, 0, 511.5, 0, focal, 383.5, 0, 0, 1);
  c.R = cv::Matx33d(x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]);
  c.C = cv::Vec3d(0.05, 0, 0.8);
  return c;
}

// The image direction of a step down from points of a book's top (3 cm above the desk) spread
// over the desk in view, against ImageDown's.
double worstAngleDeg(const Camera& cam, const ImageDown& down) {
  double worst = 0;
  int seen = 0;
  for (double x = -1.0; x <= 1.0; x += 0.1)
    for (double y = -0.6; y <= 1.6; y += 0.1) {
      const cv::Vec3d X(x, y, 0.03);
      if ((cam.R * (X - cam.C))[2] <= 0.1) continue;  // behind the camera
      const cv::Point2d p = cam.project(X), q = cam.project(X - cv::Vec3d(0, 0, 1e-4));
      if (p.x < 0 || p.y < 0 || p.x > 1023 || p.y > 767) continue;
      const cv::Point2d truth = (q - p) / cv::norm(q - p), got = down.at(p);
      worst = std::max(worst, std::acos(std::clamp(truth.dot(got), -1.0, 1.0)) * 180.0 / CV_PI);
      ++seen;
    }
  EXPECT_GT(seen, 20);
  return worst;
}

TEST(ImageDown, FromTheDeskHomographyOfAnObliqueView) {
  const Camera cam = camera(50);
  const cv::Point2d seen = cam.project({0, 0.8, 0});
  const auto down = ImageDown::fromDeskHomography(cam.deskHomography(), {1024, 768}, seen);
  ASSERT_TRUE(down);
  EXPECT_TRUE(down->focalFromHomography());
  EXPECT_NEAR(down->focalPx(), 820.0, 1.0);
  EXPECT_LT(worstAngleDeg(cam, *down), 0.5);
  // The homography's scale, sign and the plane's units do not matter.
  const cv::Matx33d mm = cam.deskHomography() * cv::Matx33d(0.001, 0, 0, 0, 0.001, 0, 0, 0, 1);
  for (const cv::Matx33d& H : {cv::Matx33d(-3.0 * cam.deskHomography()), mm}) {
    const auto d = ImageDown::fromDeskHomography(H, {1024, 768}, seen);
    ASSERT_TRUE(d);
    EXPECT_NEAR(d->focalPx(), 820.0, 1.0);
    EXPECT_LT(worstAngleDeg(cam, *d), 0.5);
  }
  // Forward and down: "down" runs towards the bottom of the image everywhere, as the default
  // has it.
  EXPECT_GT(down->at({100, 50}).y, 0.7);
  EXPECT_GT(down->at({900, 700}).y, 0.6);
  EXPECT_EQ(ImageDown().at({100, 50}), cv::Point2d(0, 1));
}

TEST(ImageDown, FromStraightAboveDownPointsToTheImageCentre) {
  // Straight down: the homography is affine and implies no focal length; "down" is towards the
  // principal point whatever the focal length.
  const Camera cam = camera(90, 1000);
  const cv::Point2d seen = cam.project({0.05, 0, 0});
  const auto down = ImageDown::fromDeskHomography(cam.deskHomography(), {1024, 768}, seen);
  ASSERT_TRUE(down);
  EXPECT_LT(worstAngleDeg(cam, *down), 0.5);
  const cv::Point2d left = down->at({100, 383.5});
  EXPECT_NEAR(left.x, 1.0, 1e-6);
  // Steep but not straight: still right, with the focal length from the homography.
  const Camera steep = camera(75, 1000);
  const auto d = ImageDown::fromDeskHomography(steep.deskHomography(), {1024, 768}, steep.project({0, 0.3, 0}));
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->focalPx(), 1000.0, 5.0);
  EXPECT_LT(worstAngleDeg(steep, *d), 0.5);
}

TEST(ImageDown, DegenerateHomographiesAreRefused) {
  const cv::Size size(1024, 768);
  EXPECT_FALSE(ImageDown::fromDeskHomography(cv::Matx33d::zeros(), size, {500, 400}));
  EXPECT_FALSE(ImageDown::fromDeskHomography(cv::Matx33d(1, 0, 0, 1, 0, 0, 0, 0, 1), size, {500, 400}));
  cv::Matx33d nan = camera(50).deskHomography();
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ImageDown::fromDeskHomography(nan, size, {500, 400}));
  EXPECT_FALSE(ImageDown::fromDeskHomography(camera(50).deskHomography(), {0, 0}, {500, 400}));
}

}  // namespace
}  // namespace rovis::roi
