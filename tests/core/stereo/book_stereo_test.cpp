#include <gtest/gtest.h>

#include "../../support/synthetic.h"
#include "camera/stereo_calibration.h"
#include "pipeline/recognition_chain.h"
#include "stereo/book_stereo.h"

namespace rovis::stereo {
namespace {

// A rig looking down at a desk: world X forward, Y left, Z up; camera 0.8 m above, tilted 50 deg.
camera::StereoCalibration rig() {
  const double f = 820, cx = 511.5, cy = 383.5, tilt = 50 * CV_PI / 180;
  // Camera axes in world: x_c = -Y, z_c = (cos t, 0, -sin t), y_c = z_c x x_c.
  const cv::Vec3d xc(0, -1, 0), zc(std::cos(tilt), 0, -std::sin(tilt));
  const cv::Vec3d yc = zc.cross(xc);
  const cv::Matx33d R(xc[0], xc[1], xc[2], yc[0], yc[1], yc[2], zc[0], zc[1], zc[2]);
  const cv::Matx33d K(f, 0, cx, 0, f, cy, 0, 0, 1);
  auto P = [&](const cv::Vec3d& C) {
    const cv::Vec3d t = -(R * C);
    return K * cv::Matx34d(R(0, 0), R(0, 1), R(0, 2), t[0], R(1, 0), R(1, 1), R(1, 2), t[1],
                           R(2, 0), R(2, 1), R(2, 2), t[2]);
  };
  camera::StereoCalibration c;
  c.P_L = P({0, 0.06, 0.8});
  c.P_R = P({0, -0.06, 0.8});
  c.image_size = {1024, 768};
  return c;
}

Corners3 bookTop(cv::Vec3d centre, double w, double l, double yaw_deg) {
  const double a = yaw_deg * CV_PI / 180, c = std::cos(a), s = std::sin(a);
  Corners3 P;
  const double u[4] = {l / 2, l / 2, -l / 2, -l / 2}, v[4] = {w / 2, -w / 2, -w / 2, w / 2};
  for (int i = 0; i < 4; ++i) P[i] = centre + cv::Vec3d(c * u[i] - s * v[i], s * u[i] + c * v[i], 0);
  return P;
}

Quad project(const cv::Matx34d& P, const Corners3& X) {
  Quad q;
  for (int i = 0; i < 4; ++i) q[i] = camera::StereoCalibration::project(P, X[i]);
  return q;
}

TEST(BookStereo, ExactProjectionsGiveExactPose) {
  const auto c = rig();
  const Corners3 X = bookTop({0.75, 0.05, 0.03}, 0.16, 0.24, 20);
  const Quad l = project(c.P_L, X), r = project(c.P_R, X);
  const cv::Mat grey(768, 1024, CV_8U, cv::Scalar(100));
  const auto b = reconstructBook(c, c.fundamental(), l, r, grey, grey, l, r, {});
  ASSERT_TRUE(b.has_value());
  for (int i = 0; i < 4; ++i) EXPECT_LT(cv::norm(b->corners_world[i] - X[i]), 1e-9);
  EXPECT_NEAR(cv::norm(b->frame.origin - cv::Vec3d(0.75, 0.05, 0.03)), 0, 1e-9);
  EXPECT_LT(b->epipolar_px, 1e-6);
  EXPECT_LT(b->corner_angle_error_deg, 1e-6);
  EXPECT_NEAR(b->frame.theta_deg, 0, 1e-6);
  EXPECT_NEAR(b->frame.phi_deg, 0, 1e-6);
  EXPECT_NEAR(b->frame.width_m * b->frame.height_m, 0.16 * 0.24, 1e-9);
}

TEST(BookStereo, BestShiftRecoversCornerCorrespondence) {
  const auto c = rig();
  const Corners3 X = bookTop({0.7, -0.1, 0.02}, 0.15, 0.2, 35);
  const Quad l = project(c.P_L, X), r = project(c.P_R, X);
  Quad rotated;
  for (int i = 0; i < 4; ++i) rotated[i] = r[(i + 1) % 4];  // right corners listed from another start
  int s = -1;
  EXPECT_LT(bestShift(c.fundamental(), l, rotated, &s), 1e-6);
  EXPECT_EQ(s, 3);
}

TEST(BookStereo, RejectsNonRectanglesAndBadMatches) {
  const auto c = rig();
  const cv::Mat grey(768, 1024, CV_8U, cv::Scalar(100));
  Corners3 X = bookTop({0.75, 0.0, 0.03}, 0.16, 0.24, 10);
  X[2] += cv::Vec3d(0.06, 0.03, 0);  // a trapezoid on the desk
  Quad l = project(c.P_L, X), r = project(c.P_R, X);
  EXPECT_FALSE(reconstructBook(c, c.fundamental(), l, r, grey, grey, l, r, {}).has_value());
  // Right outline shifted off its epipolar lines.
  const Corners3 Y = bookTop({0.75, 0.0, 0.03}, 0.16, 0.24, 10);
  l = project(c.P_L, Y);
  r = project(c.P_R, Y);
  for (auto& p : r) p.y += 6;
  EXPECT_FALSE(reconstructBook(c, c.fundamental(), l, r, grey, grey, l, r, {}).has_value());
}

TEST(BookStereo, AppearanceCheck) {
  cv::Mat a(200, 200, CV_8U), b(200, 200, CV_8U);
  cv::randu(a, 0, 255);
  cv::randu(b, 0, 255);
  const Quad q = {cv::Point2d(20, 20), {180, 20}, {180, 180}, {20, 180}};
  EXPECT_GT(quadNcc(a, q, a, q), 0.99);
  EXPECT_LT(quadNcc(a, q, b, q), 0.3);
}

// quadNcc in halves (samples taken once per outline, as matchOutlines does) gives the same value.
TEST(BookStereo, SampledNccEqualsQuadNcc) {
  cv::Mat a(200, 300, CV_8U), b(200, 300, CV_8U);
  cv::randu(a, 0, 255);
  cv::randu(b, 0, 255);
  cv::GaussianBlur(a, a, {0, 0}, 2);
  cv::GaussianBlur(b, b, {0, 0}, 2);
  const Quad q = {cv::Point2d(40, 30), {250, 42}, {238, 170}, {52, 160}};
  const Quad edge = {cv::Point2d(-20, -10), {120, 0}, {110, 90}, {-10, 80}};  // partly outside
  for (const Quad* qa : {&q, &edge})
    for (const cv::Mat* img : {&a, &b}) {
      const double whole = quadNcc(a, *qa, *img, q, kCoverGrid);
      const double halves = sampledNcc(sampleQuad(a, *qa, kCoverGrid), sampleQuad(*img, q, kCoverGrid));
      EXPECT_EQ(whole, halves);
    }
  EXPECT_GT(sampledNcc(sampleQuad(a, q, kCoverGrid), sampleQuad(a, q, kCoverGrid)), 0.999);
}

TEST(BookStereo, FitPlaneFacesTheViewpoint) {
  const auto p = fitPlane({{0, 0, 0.1}, {1, 0, 0.1}, {0, 1, 0.1}, {1, 1, 0.1}}, {0, 0, 5});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->n[2], 1.0, 1e-12);
  EXPECT_NEAR(p->signedDistance({3, 4, 0.15}), 0.05, 1e-12);
  EXPECT_FALSE(fitPlane({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, {0, 0, 5}).has_value());
}

// The whole chain on an exactly rendered pair: a textured book (with an inner frame that is not
// its border) on a plain desk, explicit ROI, no marker.
TEST(BookStereo, ChainOnRenderedPair) {
  const auto c = rig();
  const Corners3 X = bookTop({0.72, 0.03, 0.025}, 0.17, 0.25, 6);
  Corners3 inner = X;
  const cv::Vec3d o = (X[0] + X[1] + X[2] + X[3]) * 0.25;
  for (auto& p : inner) p = o + (p - o) * 0.7;
  auto render = [&](const cv::Matx34d& P) {
    return test::renderQuads({1024, 768}, 150, {{project(P, X), 50}, {project(P, inner), 90}});
  };
  const cv::Mat L = render(c.P_L), R = render(c.P_R);
  const pipeline::ChainOptions opt;  // the paper's classifier coefficients
  const auto res = pipeline::recognizeStereo(L, R, c, cv::Rect(150, 100, 724, 600), opt);
  ASSERT_EQ(res.books.size(), 1u);
  const auto& b = res.books[0];
  EXPECT_LT(maxCornerDistance(b.corners_left, project(c.P_L, X)), 0.25);
  EXPECT_LT(cv::norm(b.frame.origin - cv::Vec3d(0.72, 0.03, 0.025)), 0.001);
  EXPECT_LT(angleDifferenceDeg(b.frame.psi_deg, objectFrame(X).psi_deg, 90.0), 0.3);
  EXPECT_FALSE(b.height_above_desk_m.has_value());  // no marker: desk plane unknown
}

}  // namespace
}  // namespace rovis::stereo
