#include <gtest/gtest.h>

#include <algorithm>

#include "common/object_frame.h"
#include "common/quad.h"

namespace rovis {
namespace {

TEST(Quad, OrdersTopLeftFirstClockwise) {
  // A rectangle given counter-clockwise, starting bottom-right.
  const Quad in = {cv::Point2d(100, 80), {100, 10}, {10, 10}, {10, 80}};
  const Quad q = orderTopLeftClockwise(in);
  EXPECT_EQ(q[0], cv::Point2d(10, 10));
  EXPECT_EQ(q[1], cv::Point2d(100, 10));
  EXPECT_EQ(q[2], cv::Point2d(100, 80));
  EXPECT_EQ(q[3], cv::Point2d(10, 80));
  EXPECT_GT(signedArea(q), 0);
  EXPECT_DOUBLE_EQ(area(q), 90.0 * 70.0);
}

TEST(Quad, RotatedQuadStartsAtSmallestXPlusY) {
  const Quad in = {cv::Point2d(50, 0), {100, 40}, {60, 100}, {0, 50}};
  const Quad q = orderTopLeftClockwise(in);
  EXPECT_EQ(q[0], cv::Point2d(50, 0));  // 50 vs 50: tie broken by smaller y
  EXPECT_EQ(q[1], cv::Point2d(100, 40));
}

TEST(Quad, ConvexityAndDiagonals) {
  const Quad sq = {cv::Point2d(0, 0), {10, 0}, {10, 10}, {0, 10}};
  EXPECT_TRUE(isConvex(sq));
  const Quad bow = {cv::Point2d(0, 0), {10, 10}, {10, 0}, {0, 10}};
  EXPECT_FALSE(isConvex(bow));
  const cv::Point2d c = diagonalIntersection(sq);
  EXPECT_NEAR(c.x, 5, 1e-12);
  EXPECT_NEAR(c.y, 5, 1e-12);
}

TEST(Quad, OverlapFraction) {
  const Quad a = {cv::Point2d(0, 0), {10, 0}, {10, 10}, {0, 10}};
  const Quad b = {cv::Point2d(5, 0), {15, 0}, {15, 10}, {5, 10}};
  EXPECT_NEAR(overlapFraction(a, b), 0.5, 1e-6);
  const Quad inner = {cv::Point2d(2, 2), {4, 2}, {4, 4}, {2, 4}};
  EXPECT_NEAR(overlapFraction(inner, a), 1.0, 1e-6);
  const Quad far = {cv::Point2d(50, 50), {60, 50}, {60, 60}, {50, 60}};
  EXPECT_NEAR(overlapFraction(far, a), 0.0, 1e-6);
}

TEST(Quad, MaxCornerDistanceFindsShift) {
  const Quad a = {cv::Point2d(0, 0), {10, 0}, {10, 10}, {0, 10}};
  const Quad b = {cv::Point2d(10, 1), {10, 10}, {0, 10}, {0, 0}};
  int s = -1;
  EXPECT_NEAR(maxCornerDistance(a, b, &s), 1.0, 1e-12);
  EXPECT_EQ(s, 3);  // a[i] pairs with b[(i + 3) % 4]
}

TEST(ObjectFrame, BookOnDeskRotatedAboutZ) {
  // A 0.2 x 0.3 book centred at (0.7, 0.1, 0.03), turned by 30 degrees about Z.
  const double a = 30 * CV_PI / 180, c = std::cos(a), s = std::sin(a);
  auto at = [&](double u, double v) {  // u along the book's x axis, v along its y axis
    return cv::Vec3d(0.7 + c * u - s * v, 0.1 + s * u + c * v, 0.03);
  };
  // Object x is parallel to P2P3, y to P1P2: P1 = (-x, -y), P2 = (-x, +y), P3 = (+x, +y).
  const Corners3 P = {at(-0.15, -0.1), at(-0.15, 0.1), at(0.15, 0.1), at(0.15, -0.1)};
  const ObjectFrame f = objectFrame(P);
  EXPECT_NEAR(cv::norm(f.origin - cv::Vec3d(0.7, 0.1, 0.03)), 0, 1e-12);
  EXPECT_NEAR(f.psi_deg, 30.0, 1e-9);
  EXPECT_NEAR(f.theta_deg, 0.0, 1e-9);
  EXPECT_NEAR(f.phi_deg, 0.0, 1e-9);
  EXPECT_NEAR(f.width_m, 0.2, 1e-12);
  EXPECT_NEAR(f.height_m, 0.3, 1e-12);
  EXPECT_NEAR(f.R(2, 2), 1.0, 1e-12);  // z = x cross y points up
}

// One corner 2 mm off across a short side: taken from that side pair alone, x would turn by
// atan(2 / 300) = 0.38 degrees; the long pair, which that corner moves only along itself, holds it.
TEST(ObjectFrame, TheYawComesFromAllFourSides) {
  const double a = 20 * CV_PI / 180, c = std::cos(a), s = std::sin(a);
  auto at = [&](double u, double v) { return cv::Vec3d(0.6 + c * u - s * v, s * u + c * v, 0.04); };
  // x (P2P3) along the 0.15 m sides, y (P1P2) along the 0.25 m ones.
  Corners3 P = {at(-0.075, -0.125), at(-0.075, 0.125), at(0.075, 0.125), at(0.075, -0.125)};
  P[2] += 0.002 * cv::Vec3d(-s, c, 0);  // P3 moved along y, across the side P2P3
  const ObjectFrame f = objectFrame(P);
  EXPECT_LT(angleDifferenceDeg(f.psi_deg, 20.0), 0.2);
  EXPECT_GT(angleDifferenceDeg(f.psi_deg, 20.0), 0.05);  // it does move, by the share of the pair
  EXPECT_NEAR(f.R(2, 2), 1.0, 1e-9);
}

TEST(ObjectFrame, TiltedBookGivesPitch) {
  const double t = 10 * CV_PI / 180;
  // Rotate about world y by +10 deg: Theta = 10 with R = Rz Ry Rx.
  auto at = [&](double u, double v) {
    return cv::Vec3d(std::cos(t) * u, v, -std::sin(t) * u);
  };
  const Corners3 P = {at(-0.1, -0.1), at(-0.1, 0.1), at(0.1, 0.1), at(0.1, -0.1)};
  const ObjectFrame f = objectFrame(P);
  EXPECT_NEAR(f.theta_deg, 10.0, 1e-9);
  EXPECT_NEAR(f.psi_deg, 0.0, 1e-9);
}

TEST(Quad, InsideWithAMargin) {
  const Quad q = {cv::Point2d(0, 0), cv::Point2d(10, 0), cv::Point2d(10, 5), cv::Point2d(0, 5)};
  Quad ccw = q;
  std::reverse(ccw.begin(), ccw.end());
  for (const Quad& r : {q, ccw}) {  // either orientation
    EXPECT_TRUE(insideQuad(r, {5, 2.5}));
    EXPECT_TRUE(insideQuad(r, {10, 5}));  // on the border
    EXPECT_FALSE(insideQuad(r, {11, 2}));
    EXPECT_TRUE(insideQuad(r, {11, 2}, 1.5));
    EXPECT_FALSE(insideQuad(r, {5, -2}, 1.5));
  }
  const Quad inner = {cv::Point2d(1, 1), cv::Point2d(9, 1), cv::Point2d(9, 4), cv::Point2d(1, 4)};
  EXPECT_TRUE(quadInside(inner, q));
  EXPECT_FALSE(quadInside(q, inner));
  EXPECT_TRUE(quadInside(q, inner, 1.0));
  // A degenerate outline contains nothing.
  const Quad flat = {cv::Point2d(0, 0), cv::Point2d(0, 0), cv::Point2d(1, 0), cv::Point2d(1, 0)};
  EXPECT_FALSE(insideQuad(flat, {0.5, 0}));
}

TEST(ObjectFrame, AngleDifferenceModulo) {
  EXPECT_NEAR(angleDifferenceDeg(179, -179), 2, 1e-12);
  EXPECT_NEAR(angleDifferenceDeg(10, 190, 180), 0, 1e-12);
  EXPECT_NEAR(angleDifferenceDeg(5, 175, 180), 10, 1e-12);
}

}  // namespace
}  // namespace rovis
