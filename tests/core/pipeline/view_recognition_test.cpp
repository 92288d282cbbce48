#include <gtest/gtest.h>

#include "common/error.h"
#include "pipeline/recognition_chain.h"
#include "pipeline/view_books.h"
#include "sim/desk_scene.h"
#include "../../support/desk_scenes.h"

// The 2D recognition of one image (rovis-cli detect --left): with the desk marker in view and
// without it, on simulated desks seen obliquely from above.
namespace rovis::pipeline {
namespace {

struct Count {
  int required = 0, found = 0, detections = 0;
};

Count recognise(int first, int n, bool marker, ChainOptions o = {}) {
  o.whole_image_without_marker = true;
  Count c;
  for (int seed = first; seed < first + n; ++seed) {
    const auto r = test::renderDesk(seed, marker);
    const ViewResult v = recognizeView(r.left, std::nullopt, o);
    EXPECT_EQ(v.marker.has_value(), marker) << seed;
    EXPECT_EQ(v.roi.image_from_desk.has_value(), marker) << seed;
    c.detections += static_cast<int>(v.books.size());
    for (const auto& b : v.books) {
      if (!v.marker) continue;
      // Nothing lies on a marker in view: no outline round it (the desk's border) is a book.
      const auto& m = v.marker->corners;
      EXPECT_FALSE(quadInside(Quad{m[0], m[1], m[2], m[3]}, b.corners)) << seed;
    }
    for (const auto& t : r.truth.books) {
      if (std::max(t.occluded_left, t.occluded_right) >= 0.3 || t.in_image_left < 0.95) continue;
      ++c.required;
      for (const auto& b : v.books)
        if (maxCornerDistance(b.corners, t.corners_left) < 8) {
          ++c.found;
          break;
        }
    }
  }
  return c;
}

TEST(ViewRecognition, FindsBooksWithTheMarkersHomography) {
  // Before the marker rule the desk's own border was the only "book" (it holds every other
  // outline): 0 of 112 books found on scenes 1-40.
  const Count c = recognise(1, 10, true);
  EXPECT_GE(c.found, 0.6 * c.required) << c.found << " of " << c.required;
}

TEST(ViewRecognition, FindsBooksInTheImageWithoutTheMarker) {
  // Angles in the image, with the image tolerances (20 / 25 degrees): with the paper's 12 the
  // perspective loses most books (24 of 112 on scenes 1-40 against 78).
  const Count c = recognise(1, 10, false);
  EXPECT_GE(c.found, 0.5 * c.required) << c.found << " of " << c.required;
  ChainOptions strict;
  strict.features.image_parallel_tol_deg = strict.features.parallel_tol_deg;
  strict.features.image_perpendicular_tol_deg = strict.features.perpendicular_tol_deg;
  EXPECT_LT(recognise(1, 10, false, strict).found, c.found);
}

TEST(ViewRecognition, OutlinesWithoutASideFaceAreNoBooks) {
  // A book has a thickness, and the camera sees a face of it beyond one of its sides: sheets of
  // paper, printed frames and the desk's border have none. Scenes 1-10 with the marker: 17 of 23
  // books found / 8 false detections with the test, 15 / 18 without it.
  ChainOptions flat;
  flat.view_needs_side_face = false;
  const Count with = recognise(1, 10, true), without = recognise(1, 10, true, flat);
  EXPECT_GE(with.found, without.found);
  EXPECT_LT(with.detections - with.found, 0.6 * (without.detections - without.found))
      << with.detections << " " << with.found << " / " << without.detections << " " << without.found;
}

features::Candidate outline(const Quad& q) {
  features::Candidate c;
  c.corners = q;
  return c;
}

TEST(ViewRecognition, ASideFaceIsTheTopWithOneSideMovedOut) {
  const Quad top = {cv::Point2d(100, 100), {300, 100}, {300, 200}, {100, 200}};
  auto movedDown = [&](double px, double tilt_px = 0) {
    return outline(Quad{top[0], top[1], cv::Point2d(300, 200 + px + tilt_px), cv::Point2d(100, 200 + px)});
  };
  EXPECT_TRUE(hasSideFace(top, {movedDown(20)}, 3, 80));
  EXPECT_TRUE(hasSideFace(top, {movedDown(1), movedDown(60)}, 3, 80));
  // Beyond the range, or a bottom edge not parallel to the side (10 px over 200: 2.9 degrees
  // passes, 20 px does not).
  EXPECT_FALSE(hasSideFace(top, {movedDown(2.5)}, 3, 80));
  EXPECT_FALSE(hasSideFace(top, {movedDown(100)}, 3, 80));
  EXPECT_TRUE(hasSideFace(top, {movedDown(20, 10)}, 3, 80));
  EXPECT_FALSE(hasSideFace(top, {movedDown(20, 20)}, 3, 80));
  // Any side: a face seen to the left of the top.
  EXPECT_TRUE(hasSideFace(top, {outline(Quad{cv::Point2d(80, 100), top[1], top[2], cv::Point2d(80, 200)})}, 3, 80));
  // Not the top moved as a whole, not an outline inside it, not two sides moved.
  EXPECT_FALSE(hasSideFace(top, {outline(Quad{cv::Point2d(100, 120), {300, 120}, {300, 220}, {100, 220}})}, 3, 80));
  EXPECT_FALSE(hasSideFace(top, {outline(Quad{top[0], top[1], cv::Point2d(300, 180), cv::Point2d(100, 180)})}, 3, 80));
  EXPECT_FALSE(hasSideFace(top, {outline(Quad{top[0], cv::Point2d(320, 100), cv::Point2d(320, 220), cv::Point2d(100, 220)})}, 3, 80));
  EXPECT_FALSE(hasSideFace(top, {}, 3, 80));
}

TEST(ViewRecognition, RejectsASideFaceRangeThatIsNone) {
  ChainOptions o;
  o.view_side_face_max_px = o.view_side_face_min_px;
  EXPECT_THROW(o.check(), Error);
  o = {};
  o.view_side_face_min_px = -1;
  EXPECT_THROW(o.check(), Error);
}

}  // namespace
}  // namespace rovis::pipeline
