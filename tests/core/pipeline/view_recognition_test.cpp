#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "common/error.h"
#include "pipeline/recognition_chain.h"
#include "pipeline/view_books.h"
#include "segmentation/boundary_segmentation.h"
#include "sim/desk_scene.h"
#include "../../support/desk_scenes.h"

// The 2D recognition of one image (rovis-cli detect --left): with the desk marker in view and
// without it, on simulated desks seen obliquely from above.
namespace rovis::pipeline {
namespace {

struct Count {
  int required = 0, found = 0, detections = 0;
};

Count recognise(int first, int n, bool marker, ChainOptions o = {}, double lux = 500) {
  o.whole_image_without_marker = true;
  Count c;
  for (int seed = first; seed < first + n; ++seed) {
    const auto r = test::renderDesk(seed, marker, lux);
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
  // paper, printed frames and the desk's border have none. Scenes 1-10 with the marker: 18 of 23
  // books found / 5 false detections with the test (8 beyond any side, without the run-on test),
  // 15 / 18 without it; at 60 lx 14 / 5 and 11 / 20.
  ChainOptions flat;
  flat.view_side_face.enabled = false;
  for (const double lux : {500.0, 60.0}) {
    const Count with = recognise(1, 10, true, {}, lux), without = recognise(1, 10, true, flat, lux);
    EXPECT_GE(with.found, without.found) << lux;
    EXPECT_LT(with.detections - with.found, 0.75 * (without.detections - without.found))
        << lux << ": " << with.detections << " " << with.found << " / " << without.detections
        << " " << without.found;
  }
}

// The segmentation of a grey image as the chain makes it (smoothed, 3x3 Sobel).
segmentation::Segmentation segmented(const cv::Mat& grey) {
  segmentation::Segmentation s;
  s.roi.rect = cv::Rect(0, 0, grey.cols, grey.rows);
  s.smoothed = segmentation::smoothRoi(grey, s.roi, segmentation::BoundaryOptions{}.blur_sigma_px);
  segmentation::gradients(s.smoothed, &s.dx, &s.dy);
  return s;
}

// A top (grey 200) on a desk (100), from (100, 100) to (300, 200), with a face band of grey
// `face` from its near side down to y = 200 + band_px over x in [100, face_to_x).
cv::Mat deskWithTop(int band_px, int face, int face_to_x = 300) {
  cv::Mat img(320, 400, CV_8U, cv::Scalar(100));
  if (band_px > 0) img(cv::Rect(100, 200, face_to_x - 100, band_px)).setTo(face);
  img(cv::Rect(100, 100, 200, 100)).setTo(200);
  return img;
}

TEST(ViewRecognition, ASideFaceIsAnEdgeParallelToASideBeyondIt) {
  const Quad top = {cv::Point2d(100, 100), {299.5, 100}, {299.5, 199.5}, {100, 199.5}};
  const ViewSideFaceOptions o;
  EXPECT_TRUE(hasSideFace(top, segmented(deskWithTop(15, 150)), o));
  EXPECT_TRUE(hasSideFace(top, segmented(deskWithTop(40, 150)), o));
  // A flat rectangle: only its own border, whose blurred flank is no ridge of its own.
  EXPECT_FALSE(hasSideFace(top, segmented(deskWithTop(0, 0)), o));
  // A face edge too faint against the border (10 against 90 grey levels), too near (2 px),
  // beyond max_px, or along only half of the side.
  EXPECT_FALSE(hasSideFace(top, segmented(deskWithTop(15, 110)), o));
  EXPECT_FALSE(hasSideFace(top, segmented(deskWithTop(2, 150)), o));
  ViewSideFaceOptions near = o;
  near.max_px = 10;
  EXPECT_FALSE(hasSideFace(top, segmented(deskWithTop(15, 150)), near));
  EXPECT_FALSE(hasSideFace(top, segmented(deskWithTop(15, 150, 200)), o));
  // An edge 60 px beyond a top 100 px high is more than half its extent: no face of this top
  // (a sheet of paper near the desk's border), unless any fraction is allowed.
  EXPECT_FALSE(hasSideFace(top, segmented(deskWithTop(60, 150)), o));
  ViewSideFaceOptions any_height = o;
  any_height.max_fraction = 1.0;
  EXPECT_TRUE(hasSideFace(top, segmented(deskWithTop(60, 150)), any_height));
  // An edge that runs on past the side's ends at the same offset (a band from x = 40 to 360
  // under a top from 100 to 300: the desk's grain, a longer object) is no face of this top.
  cv::Mat long_band(320, 400, CV_8U, cv::Scalar(100));
  long_band(cv::Rect(40, 200, 320, 15)).setTo(150);
  long_band(cv::Rect(100, 100, 200, 100)).setTo(200);
  EXPECT_FALSE(hasSideFace(top, segmented(long_band), o));
  ViewSideFaceOptions no_run_on_test = o;
  no_run_on_test.max_run_on = 1;
  EXPECT_TRUE(hasSideFace(top, segmented(long_band), no_run_on_test));
  // The same face to the left of a top turned by 90 degrees: a face turned away from "down"
  // (by default the bottom of the image) is not seen, unless any side is allowed or "down"
  // points that way (a view from above, left of the image centre).
  cv::Mat turned;
  cv::rotate(deskWithTop(15, 150), turned, cv::ROTATE_90_CLOCKWISE);
  const Quad top90 = {cv::Point2d(120.5, 100), {220, 100}, {220, 299.5}, {120.5, 299.5}};
  EXPECT_FALSE(hasSideFace(top90, segmented(turned), o));
  ViewSideFaceOptions any_side = o;
  any_side.min_facing = -1;
  EXPECT_TRUE(hasSideFace(top90, segmented(turned), any_side));
  // From straight above (an affine desk homography) "down" points to the image centre: with the
  // centre at x = 39.5, left of the turned top, its left face is turned towards the camera ...
  const cv::Matx33d from_above(1000, 0, 100, 0, 1000, 200, 0, 0, 1);  // desk metres -> pixels
  const auto right_of_centre = roi::ImageDown::fromDeskHomography(from_above, {80, 400}, {150, 200});
  ASSERT_TRUE(right_of_centre);
  EXPECT_TRUE(hasSideFace(top90, segmented(turned), o, *right_of_centre));
  // ... and with the centre above the first top (y = 49.5), the face below its near side is
  // turned away: what the image shows there would be the desk.
  EXPECT_TRUE(hasSideFace(top, segmented(deskWithTop(15, 150)), o));
  const auto below_centre = roi::ImageDown::fromDeskHomography(from_above, {400, 100}, {150, 200});
  ASSERT_TRUE(below_centre);
  EXPECT_FALSE(hasSideFace(top, segmented(deskWithTop(15, 150)), o, *below_centre));
}

// A 2D outline with edge evidence `evidence` (Candidate::evidence: every side backed alike).
Book2D outlineWithEvidence(const Quad& q, double evidence) {
  Book2D b;
  b.corners = q;
  b.candidate.corners = q;
  double perimeter = 0;
  for (int k = 0; k < 4; ++k) perimeter += cv::norm(q[(k + 1) % 4] - q[k]);
  b.candidate.side_support.fill(0.5 * (1 + evidence / perimeter));
  return b;
}

TEST(ViewRecognition, ABandInsideACoverGivesWayToTheBorderBeyondIt) {
  const Quad inner = {cv::Point2d(100, 100), {300, 100}, {300, 200}, {100, 200}};
  const Quad up = {cv::Point2d(100, 80), {300, 80}, {300, 200}, {100, 200}};     // far side out
  const Quad down = {cv::Point2d(100, 100), {300, 100}, {300, 220}, {100, 220}};  // near side out
  auto reordered = [](const std::vector<Book2D>& P, double fraction) {
    std::vector<int> order = {0, 1};
    nestedTiesLargerFirst(P, fraction, &order);
    return order;
  };
  EXPECT_NEAR(outlineWithEvidence(up, 590).candidate.evidence(), 590, 1e-9);
  // Within 5 % of the inner outline's evidence: the larger first.
  EXPECT_EQ(reordered({outlineWithEvidence(inner, 600), outlineWithEvidence(up, 590)}, 0.05),
            (std::vector<int>{1, 0}));
  // Not beyond the lower side (there the outer line can be a side face's bottom), not outside
  // the tie window, not with the rule off.
  EXPECT_EQ(reordered({outlineWithEvidence(inner, 600), outlineWithEvidence(down, 590)}, 0.05),
            (std::vector<int>{0, 1}));
  EXPECT_EQ(reordered({outlineWithEvidence(inner, 600), outlineWithEvidence(up, 540)}, 0.05),
            (std::vector<int>{0, 1}));
  EXPECT_EQ(reordered({outlineWithEvidence(inner, 600), outlineWithEvidence(up, 590)}, 0.0),
            (std::vector<int>{0, 1}));
  // Seen from straight above with the image centre above the outlines (y = 49.5), "down" points
  // up the image there: the far side is the one turned towards the camera, the near one not.
  const auto from_above = roi::ImageDown::fromDeskHomography(
      cv::Matx33d(1000, 0, 100, 0, 1000, 200, 0, 0, 1), {400, 100}, {150, 200});
  ASSERT_TRUE(from_above);
  auto reorderedSeen = [&](const std::vector<Book2D>& P) {
    std::vector<int> order = {0, 1};
    nestedTiesLargerFirst(P, 0.05, &order, *from_above);
    return order;
  };
  EXPECT_EQ(reorderedSeen({outlineWithEvidence(inner, 600), outlineWithEvidence(up, 590)}),
            (std::vector<int>{0, 1}));
  EXPECT_EQ(reorderedSeen({outlineWithEvidence(inner, 600), outlineWithEvidence(down, 590)}),
            (std::vector<int>{1, 0}));
}

TEST(ViewRecognition, RejectsSideFaceOptionsThatMeanNothing) {
  for (int k = 0; k < 7; ++k) {
    ChainOptions o;
    if (k == 0) o.view_side_face.max_px = o.view_side_face.min_px;
    if (k == 1) o.view_side_face.min_px = -1;
    if (k == 2) o.view_side_face.contrast = 0;
    if (k == 3) o.view_side_face.support = 1.5;
    if (k == 4) o.view_side_face.max_fraction = 0;
    if (k == 5) o.view_side_face.min_facing = 1.5;
    if (k == 6) o.view_side_face.max_run_on = -0.1;
    EXPECT_THROW(o.check(), Error) << k;
  }
}

}  // namespace
}  // namespace rovis::pipeline
