#include <gtest/gtest.h>

#include "../../support/synthetic.h"
#include "common/error.h"
#include "features/book_candidates.h"

namespace rovis::features {
namespace {

using segmentation::Line;
using segmentation::Segmentation;

ImageRoi whole(const cv::Mat& m) { return {cv::Rect(0, 0, m.cols, m.rows), {}, {}, {}}; }

TEST(BookCandidates, OneRectangleGivesOneCandidateWithItsCorners) {
  const Quad q = test::rotatedRect({320, 240}, 240, 160, 25);
  const cv::Mat img = test::renderQuads({640, 480}, 60, {{q, 190}});
  const Segmentation s = segmentation::segment(img, whole(img), {});
  const auto cands = findCandidates(s, {});
  ASSERT_EQ(cands.size(), 1u);
  EXPECT_LT(maxCornerDistance(cands[0].corners, q), 2.5);
  // Top-left first, clockwise.
  EXPECT_GT(signedArea(cands[0].corners), 0);
  EXPECT_EQ(topLeftShift(cands[0].corners), 0);
  EXPECT_GT(cands[0].minSupport(), 0.9);
}

// A segmentation made of the given lines only, each drawn into the edge map with gradients
// across it (as the border of a filled shape has), so that every side is fully supported.
Segmentation handMade(const std::vector<Line>& lines) {
  Segmentation s;
  s.roi = {cv::Rect(0, 0, 400, 400), {}, {}, {}};
  s.edges = cv::Mat::zeros(400, 400, CV_8U);
  s.dx = cv::Mat::zeros(400, 400, CV_16S);
  s.dy = cv::Mat::zeros(400, 400, CV_16S);
  s.lines = lines;
  for (const auto& l : lines) {
    const cv::Point2d f = l.foot(), d = l.direction();
    cv::line(s.edges, f - d * 1000, f + d * 1000, 255, 1);
    cv::line(s.dx, f - d * 1000, f + d * 1000, cv::Scalar(std::lround(100 * l.normal().x)), 1);
    cv::line(s.dy, f - d * 1000, f + d * 1000, cv::Scalar(std::lround(100 * l.normal().y)), 1);
  }
  return s;
}

// A line with normal angle theta through the point (x, y).
Line through(double theta, double x, double y) {
  return Line{x * std::cos(theta) + y * std::sin(theta), theta, 100};
}

// The paper's 12 degrees hold on the desk (here a homography that is the identity, so desk
// angles are the image's); without the desk's homography the image's tolerances do.
Segmentation onDesk(Segmentation s) {
  s.roi.image_from_desk = cv::Matx33d::eye();
  return s;
}

TEST(BookCandidates, ParallelToleranceIsTwelveDegreesOnTheDesk) {
  // Two verticals and two horizontals; tilt one horizontal.
  auto make = [](double tilt_deg) {
    const double t = CV_PI / 2 + tilt_deg * CV_PI / 180;
    return handMade({Line{100, 0, 100}, Line{300, 0, 100}, Line{100, CV_PI / 2, 100}, through(t, 200, 300)});
  };
  FeatureOptions o;
  o.perpendicular_tol_deg = 30;  // isolate the parallel test
  o.image_perpendicular_tol_deg = 30;
  EXPECT_EQ(findCandidates(onDesk(make(11.0)), o).size(), 1u);
  EXPECT_EQ(findCandidates(onDesk(make(13.0)), o).size(), 0u);
  EXPECT_EQ(findCandidates(make(19.0), o).size(), 1u);
  EXPECT_EQ(findCandidates(make(21.0), o).size(), 0u);
}

TEST(BookCandidates, PerpendicularToleranceIsTwelveDegreesOnTheDesk) {
  auto make = [](double skew_deg) {
    const double t = CV_PI / 2 + skew_deg * CV_PI / 180;
    return handMade({Line{100, 0, 100}, Line{300, 0, 100}, through(t, 200, 100), through(t, 200, 300)});
  };
  EXPECT_EQ(findCandidates(onDesk(make(11.0)), {}).size(), 1u);
  EXPECT_EQ(findCandidates(onDesk(make(13.0)), {}).size(), 0u);
  EXPECT_EQ(findCandidates(make(24.0), {}).size(), 1u);
  EXPECT_EQ(findCandidates(make(26.0), {}).size(), 0u);
}

TEST(BookCandidates, UnsupportedSidesAreRejected) {
  // Only three sides of the rectangle exist in the image.
  const Quad q = test::rotatedRect({320, 240}, 240, 160, 0);
  cv::Mat img = test::renderQuads({640, 480}, 60, {{q, 190}});
  const Segmentation full = segmentation::segment(img, whole(img), {});
  Segmentation s = full;
  s.edges = full.edges.clone();  // cv::Mat copies share pixels
  // Erase the edges of the bottom side but keep its Hough line.
  s.edges(cv::Rect(0, 300, 640, 30)).setTo(0);
  EXPECT_EQ(findCandidates(full, {}).size(), 1u);
  EXPECT_EQ(findCandidates(s, {}).size(), 0u);
}

TEST(BookCandidates, BadOptions) {
  FeatureOptions o;
  o.parallel_tol_deg = -1;
  EXPECT_THROW(o.check(), Error);
  o = {};
  o.min_side_support = 2;
  EXPECT_THROW(o.check(), Error);
}

// Corners are intersections of sub-pixel lines (segmentation/line_refinement.h): a small
// fraction of a pixel from the exact corners of anti-aliased renders, against up to 2 px for
// raw Hough lines.
TEST(BookCandidates, SubPixelCornersOnAntiAliasedEdges) {
  for (double angle : {0.0, 7.3, 25.0, 41.0, 63.0}) {
    const Quad q = test::rotatedRect({320.37, 241.81}, 231.4, 163.9, angle);
    const cv::Mat img = test::renderQuads({640, 480}, 55, {{q, 185}});
    segmentation::BoundaryOptions bo;
    const auto refined = findCandidates(segmentation::segment(img, whole(img), bo), {});
    bo.refine_lines = false;
    const auto raw = findCandidates(segmentation::segment(img, whole(img), bo), {});
    ASSERT_EQ(refined.size(), 1u) << angle;
    ASSERT_EQ(raw.size(), 1u) << angle;
    EXPECT_LT(maxCornerDistance(refined[0].corners, q), 0.15) << "angle " << angle;
    if (angle != 0.0) {
      EXPECT_GT(maxCornerDistance(raw[0].corners, q), 0.3) << "angle " << angle;
    }
  }
}

}  // namespace
}  // namespace rovis::features

namespace rovis::features {
namespace {

// Seen obliquely, a book turned 45 degrees on the desk has image angles far from 90 degrees; the
// paper's 12 degree tolerance then holds only when angles are measured on the desk plane.
TEST(BookCandidates, AnglesOnTheDeskPlane) {
  const cv::Matx33d H(1400, 0, 150, 0, 700, 150, 0, 1.2, 1);  // strong foreshortening in y
  Quad desk_rect = test::rotatedRect({0.25, 0.22}, 0.22, 0.16, 45);
  Quad img_rect;
  for (int k = 0; k < 4; ++k) {
    const cv::Vec3d h = H * cv::Vec3d(desk_rect[k].x, desk_rect[k].y, 1);
    img_rect[k] = {h[0] / h[2], h[1] / h[2]};
  }
  img_rect = orderTopLeftClockwise(img_rect);
  const cv::Mat img = test::renderQuads({800, 600}, 60, {{img_rect, 190}});
  segmentation::Segmentation s = segmentation::segment(img, {cv::Rect(0, 0, 800, 600), {}, {}, {}}, {});
  // The image angle at a corner is well off 90 degrees.
  const cv::Point2d u = img_rect[1] - img_rect[0], v = img_rect[3] - img_rect[0];
  const double ang = std::acos(u.dot(v) / (cv::norm(u) * cv::norm(v))) * 180 / CV_PI;
  EXPECT_GT(std::abs(ang - 90), 15.0);
  EXPECT_EQ(findCandidates(s, {}).size(), 0u);
  s.roi.image_from_desk = H;
  const auto c = findCandidates(s, {});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_LT(maxCornerDistance(c[0].corners, img_rect), 2.5);
}

}  // namespace
}  // namespace rovis::features

namespace rovis::features {
namespace {

// "Top + side face" of a box whose top has no contrast against the face below it (one colour):
// the top's other three sides, the face's bottom 12 px lower and offset by 8 px, and the short
// vertical edges between them that no Hough line follows.
TEST(BookCandidates, TopPlusSideFaceWithTwoCutCornersIsMarked) {
  const Quad top = {cv::Point2d(100, 100), {300, 100}, {300, 200}, {100, 200}};
  const Quad face = {cv::Point2d(100, 200), {300, 200}, {308, 212}, {108, 212}};
  const cv::Mat img = test::renderQuads({400, 320}, 60, {{top, 190}, {face, 190}});
  const Segmentation s = segmentation::segment(img, whole(img), {});
  const Quad outline = {cv::Point2d(100, 100), {300, 100}, {300, 212}, {100, 212}};
  auto nearest = [&](const std::vector<Candidate>& cands) {
    const Candidate* best = nullptr;
    for (const auto& c : cands)
      if (!best || maxCornerDistance(c.corners, outline) < maxCornerDistance(best->corners, outline)) best = &c;
    return best;
  };
  FeatureOptions o;
  const auto cands = findCandidates(s, o);
  const Candidate* c = nearest(cands);
  ASSERT_NE(c, nullptr);
  EXPECT_LT(maxCornerDistance(c->corners, outline), 2.0);
  EXPECT_EQ(c->side_face_side, 2);  // the bottom side: corners 2 and 3 are cut
  for (const auto& other : cands) {
    if (other.side_face_side < 0) {
      EXPECT_GT(maxCornerDistance(other.corners, outline), 2.0);
    }
  }
  o.side_face_outlines = false;
  const Candidate* off = nearest(findCandidates(s, o));
  EXPECT_TRUE(off == nullptr || maxCornerDistance(off->corners, outline) > 2.0);
  // A rectangle with every corner backed is no "top + side face".
  const cv::Mat plain = test::renderQuads({400, 320}, 60, {{outline, 190}});
  const auto pc = findCandidates(segmentation::segment(plain, whole(plain), {}), FeatureOptions{});
  ASSERT_FALSE(pc.empty());
  EXPECT_EQ(pc[0].side_face_side, -1);
}

}  // namespace
}  // namespace rovis::features
