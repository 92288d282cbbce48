// The box model's side faces (pipeline/side_faces.h) on a rendered book whose cover carries a
// spine band of the spine's colour along its near side (scene 14, book 3: the top's border
// there has no contrast, the band's inner edge has).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "camera/triangulation.h"
#include "common/error.h"
#include "pipeline/recognition_chain.h"
#include "pipeline/side_faces.h"
#include "segmentation/boundary_segmentation.h"
#include "sim/desk_scene.h"
#include "../../support/desk_scenes.h"

namespace rovis::pipeline {
namespace {

// The largest corner distance of the reported book nearest to `book` in the left view.
double nearestReported(const sim::StereoRender& r, const camera::StereoCalibration& calib,
                       const sim::BookTruth& book, const ChainOptions& o) {
  double best = 1e9;
  for (const auto& b : recognizeStereo(r.left, r.right, calib, std::nullopt, o).books)
    best = std::min(best, maxCornerDistance(b.corners_left, book.corners_left));
  return best;
}

Quad project(const cv::Matx34d& P, const Corners3& X) {
  Quad q;
  for (int i = 0; i < 4; ++i) q[i] = camera::StereoCalibration::project(P, X[i]);
  return q;
}

TEST(SideFaces, ExtendsACoverPartToTheSeenFaceBottom) {
  const sim::RigOptions rig;
  const camera::StereoCalibration calib = sim::rigCalibration(rig);
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(14), rig, {}, {}, 14);
  const sim::BookTruth& book = r.truth.books.at(3);
  const ViewResult lv = recognizeView(r.left, std::nullopt, ChainOptions{});
  const stereo::Plane desk{{0, 0, 1}, 0.0};  // the simulator's desk top (world Z = 0)
  const Corners3& T = book.corners_world;
  // Which side faces the camera: the one whose face the box model sees.
  const Quad truth_left = project(calib.P_L, T);
  for (int i = 0; i < 4; ++i) ASSERT_LT(cv::norm(truth_left[i] - book.corners_left[i]), 0.5);
  // The true top: its own face bottoms are seen, nothing to extend.
  EXPECT_FALSE(extendToSideFaces(T, truth_left, project(calib.P_R, T), lv, calib, desk).has_value());
  EXPECT_GT(sideFaceEvidence(T, lv, calib, desk), 0.8);
  // The cover part that stops at the band (18 mm inside the near side, corners 2 and 3): moved
  // back out to the true near side.
  Corners3 part = T;
  const cv::Vec3d in = (T[1] - T[2]) / cv::norm(T[1] - T[2]);
  part[2] += in * 0.018;
  part[3] += in * 0.018;
  const auto e = extendToSideFaces(part, project(calib.P_L, part), project(calib.P_R, part), lv, calib, desk);
  ASSERT_TRUE(e.has_value());
  const Quad truth_right = project(calib.P_R, T);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(cv::norm(e->ideal_left[i] - truth_left[i]), 2.5) << i << " " << e->ideal_left[i];
    EXPECT_LT(cv::norm(e->ideal_right[i] - truth_right[i]), 2.5) << i << " " << e->ideal_right[i];
  }
  // "Top + side face" is the other reading of such an outline; with the face bottom seen below
  // the band, the extension is the one with evidence.
  EXPECT_LT(sideFaceEvidence(part, lv, calib, desk), 0.6);
}

// A box 3 cm high, turned by 20 degrees on the desk: each side of its top is measured at the top's
// height from the two views' lines, each bottom edge of a side face on the desk; a side running
// along the epipolar lines (a horizontal rig's horizontal line) has no measurable height.
TEST(SideLineHeight, TopSidesAtTheTopsHeightFaceBottomsOnTheDesk) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const stereo::Plane desk{{0, 0, 1}, 0.0};
  const double h = 0.03, c = std::cos(20 * CV_PI / 180), s = std::sin(20 * CV_PI / 180);
  Corners3 top, bottom;
  const cv::Vec2d half[4] = {{0.10, 0.07}, {0.10, -0.07}, {-0.10, -0.07}, {-0.10, 0.07}};
  for (int i = 0; i < 4; ++i) {
    const cv::Vec3d X(0.7 + c * half[i][0] - s * half[i][1], s * half[i][0] + c * half[i][1], h);
    top[i] = X;
    bottom[i] = X - cv::Vec3d(0, 0, h);
  }
  const Quad tl = project(calib.P_L, top), tr = project(calib.P_R, top);
  const Quad bl = project(calib.P_L, bottom), br = project(calib.P_R, bottom);
  for (int k = 0; k < 4; ++k) {
    const auto at_top = sideLineHeight(tl, tr, k, calib, calib.fundamental(), desk, 0.15);
    const auto at_desk = sideLineHeight(bl, br, k, calib, calib.fundamental(), desk, 0.15);
    ASSERT_TRUE(at_top.has_value()) << k;
    ASSERT_TRUE(at_desk.has_value()) << k;
    EXPECT_NEAR(*at_top, h, 1e-6) << k;
    EXPECT_NEAR(*at_desk, 0.0, 1e-6) << k;
  }
  // "Top + front face": the lateral sides on the top, the near side on the face's bottom. The
  // near side is on the desk although the outline's corners are not.
  const cv::Vec3d lat1 = lineThrough(tl[1], tl[2]), lat3 = lineThrough(tl[3], tl[0]);
  const cv::Vec3d near_l = lineThrough(bl[2], bl[3]);
  const cv::Vec3d lat1r = lineThrough(tr[1], tr[2]), lat3r = lineThrough(tr[3], tr[0]);
  const cv::Vec3d near_r = lineThrough(br[2], br[3]);
  Quad ol = tl, orr = tr;
  ASSERT_TRUE(meetLines(lat1, near_l, &ol[2]) && meetLines(near_l, lat3, &ol[3]));
  ASSERT_TRUE(meetLines(lat1r, near_r, &orr[2]) && meetLines(near_r, lat3r, &orr[3]));
  const auto near_side = sideLineHeight(ol, orr, 2, calib, calib.fundamental(), desk, 0.15);
  ASSERT_TRUE(near_side.has_value());
  EXPECT_LT(*near_side, 0.1 * h);
  // A side along the epipolar lines: no height.
  const Quad flat_l = {cv::Point2d(300, 400), {500, 400}, {520, 500}, {280, 500}};
  Quad flat_r = flat_l;
  for (auto& p : flat_r) p.x -= 90;
  EXPECT_FALSE(sideLineHeight(flat_l, flat_r, 0, calib, calib.fundamental(), desk, 0.15).has_value());
  EXPECT_TRUE(sideLineHeight(flat_l, flat_r, 1, calib, calib.fundamental(), desk, 0.15).has_value());
  // The chain's options for it.
  ChainOptions o;
  o.side_line_drop = 0;
  EXPECT_THROW(o.check(), Error);
  o.side_line_drop = 0.5;
  o.side_line_min_sin = -0.1;
  EXPECT_THROW(o.check(), Error);
}

// "Top + front face" of a box whose face has the top's grey, with the box's shadow on the desk in
// front of it ending where the box model looks for the face bottom below that outline: the
// shadow's edge backs "something below", and the lift is refused, unless the near side was
// measured on the desk in 3D (on_desk), which the shadow cannot fake.
TEST(SideFaces, ASideMeasuredOnTheDeskIsLiftedOverACastShadow) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const stereo::Plane desk{{0, 0, 1}, 0.0};
  const double h = 0.03;
  Corners3 top, bottom;
  const cv::Vec2d at[4] = {{0.80, 0.07}, {0.80, -0.07}, {0.60, -0.07}, {0.60, 0.07}};
  for (int i = 0; i < 4; ++i) {
    top[i] = cv::Vec3d(at[i][0], at[i][1], h);
    bottom[i] = cv::Vec3d(at[i][0], at[i][1], 0);
  }
  const Quad tl = project(calib.P_L, top), tr = project(calib.P_R, top);
  const Quad bl = project(calib.P_L, bottom), br = project(calib.P_R, bottom);
  // The outline down the near face (side 2, corners 2-3) in both views.
  auto down = [](const Quad& t, const Quad& b) {
    Quad o = t;
    const cv::Vec3d near = lineThrough(b[2], b[3]);
    EXPECT_TRUE(meetLines(lineThrough(t[1], t[2]), near, &o[2]));
    EXPECT_TRUE(meetLines(near, lineThrough(t[3], t[0]), &o[3]));
    return o;
  };
  const Quad ol = down(tl, bl), orr = down(tr, br);
  Corners3 P;
  for (int i = 0; i < 4; ++i) P[i] = camera::triangulate(calib.P_L, calib.P_R, ol[i], orr[i]).X;
  // Where the box of that outline puts its face bottom: its near corners dropped onto the desk.
  const stereo::Plane level{desk.n, desk.d + stereo::meanHeight(desk, P)};
  std::array<cv::Point2d, 2> below;
  for (int e = 0; e < 2; ++e) {
    const auto X = stereo::backProject(calib.P_L, ol[2 + e], level);
    ASSERT_TRUE(X.has_value());
    below[static_cast<size_t>(e)] = camera::StereoCalibration::project(calib.P_L, *X - desk.n * level.d);
  }
  // Desk 120, top and front face 200, the shadow 60 from the face's bottom to that line.
  auto render = [&](bool shadow) {
    cv::Mat img(calib.image_size, CV_8U, cv::Scalar(120));
    auto fill = [&](std::vector<cv::Point2d> poly, int grey) {
      std::vector<cv::Point> p;
      for (const auto& x : poly) p.emplace_back(cvRound(x.x), cvRound(x.y));
      cv::fillConvexPoly(img, p, cv::Scalar(grey), cv::LINE_AA);
    };
    if (shadow) fill({bl[2], bl[3], below[1], below[0]}, 60);
    fill({tl[0], tl[1], tl[2], tl[3]}, 200);
    fill({tl[2], tl[3], bl[3], bl[2]}, 200);
    cv::GaussianBlur(img, img, cv::Size(), 1.0);
    ViewResult v;
    v.roi.rect = cv::Rect(0, 0, img.cols, img.rows);
    v.segmentation.roi = v.roi;
    v.segmentation.smoothed = img;
    return v;
  };
  const ViewResult lv = render(true);
  const SideFaceOptions so;
  EXPECT_FALSE(liftSideFaces(P, ol, orr, lv, calib, desk, so).has_value());
  std::array<bool, 4> on_desk{};
  on_desk[2] = true;
  const auto lifted = liftSideFaces(P, ol, orr, lv, calib, desk, so, on_desk);
  ASSERT_TRUE(lifted.has_value());
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(cv::norm(lifted->ideal_left[i] - tl[i]), 1.0) << i;
    EXPECT_LT(cv::norm(lifted->ideal_right[i] - tr[i]), 1.0) << i;
  }
  // Without the shadow the desk below is empty and the lift needs no measurement.
  EXPECT_TRUE(liftSideFaces(P, ol, orr, render(false), calib, desk, so).has_value());
}
}  // namespace
}  // namespace rovis::pipeline

namespace rovis::pipeline {
namespace {

// Scene 14, book 2: a dark green cover over a near-black spine. The top's border against the
// spine has no contrast; its only outline is "top + spine" (the spine's bottom on the desk), and
// the box's vertical edges cut both of that side's corners. Found as that outline, lifted to the
// top (features::FeatureOptions::side_face_outlines), and not without it.
TEST(SideFaces, ADarkSpineUnderADarkCoverIsFoundAsTopPlusSideFace) {
  const sim::RigOptions rig;
  const camera::StereoCalibration calib = sim::rigCalibration(rig);
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(14), rig, {}, {}, 14);
  const sim::BookTruth& book = r.truth.books.at(2);
  auto nearest = [&](const ChainOptions& o) { return nearestReported(r, calib, book, o); };
  EXPECT_LT(nearest(ChainOptions{}), 3.0);
  ChainOptions off;
  off.features.side_face_outlines = false;
  EXPECT_GT(nearest(off), 8.0);
  // Alone (2D), such an outline is no book.
  for (const auto& b : recognizeView(r.left, std::nullopt, ChainOptions{}).books)
    EXPECT_LT(b.candidate.side_face_side, 0);
}

}  // namespace
}  // namespace rovis::pipeline

namespace rovis::pipeline {
namespace {

// Scene 143, book 0 (2.3 cm thick): the chosen outline runs down its near side face to the
// desk, and the lift to the top's edge is judged on the box's vertical edges at the lifted
// corners, 9-10 px long here. Judged only from 10 px on, the outline is reported 11 px off.
// Since the selection predicts side faces from the tops' level heights
// (ChainOptions::selection_level_grid), the top itself wins there and the book is found either
// way; with the corners' heights in both runs, this is the lift's rule alone.
TEST(SideFaces, AThinBooksShortVerticalEdgesLiftItsTop) {
  const sim::RigOptions rig;
  const camera::StereoCalibration calib = sim::rigCalibration(rig);
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(143), rig, {}, {}, 143);
  const sim::BookTruth& book = r.truth.books.at(0);
  ChainOptions corners;
  corners.selection_level_grid = 0;
  EXPECT_LT(nearestReported(r, calib, book, corners), 6.0);
  ChainOptions long_edges = corners;
  long_edges.side_faces.min_vertical_px = 10;
  EXPECT_GT(nearestReported(r, calib, book, long_edges), 8.0);
  long_edges.selection_level_grid = ChainOptions{}.selection_level_grid;
  EXPECT_LT(nearestReported(r, calib, book, long_edges), 6.0);
  EXPECT_LT(nearestReported(r, calib, book, ChainOptions{}), 6.0);
}

// Scene 95, book 2: its right outline runs down a side face, so two of the match's corners
// triangulate 2-4 cm below the others. From the corners' heights the box model put that side's
// face bottom elsewhere and "lifted" the wrong side; from the height of the level plane that
// carries the left cover onto the right view (ChainOptions::level_cover_spread_m) the book is
// found.
TEST(SideFaces, ATopWhoseCornersDisagreeInHeightTakesTheCoversLevel) {
  const sim::RigOptions rig;
  const camera::StereoCalibration calib = sim::rigCalibration(rig);
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(95), rig, {}, {}, 95);
  const sim::BookTruth& book = r.truth.books.at(2);
  auto nearest = [&](const ChainOptions& o) { return nearestReported(r, calib, book, o); };
  // The lift judged on short vertical edges (AThinBooksShortVerticalEdgesLiftItsTop) and the
  // selection's level tops (ChainOptions::selection_level_grid) also find this book without the
  // level height: judged from 10 px on and with the corners' heights, to see this rule alone.
  ChainOptions level;
  level.side_faces.min_vertical_px = 10;
  level.selection_level_grid = 0;
  EXPECT_LT(nearest(level), 5.0);
  EXPECT_LT(nearest(ChainOptions{}), 5.0);
  ChainOptions corners_only = level;
  corners_only.level_cover_spread_m = 1.0;  // never
  EXPECT_GT(nearest(corners_only), 8.0);
  ChainOptions bad;
  bad.level_cover_spread_m = 0;
  EXPECT_THROW(bad.check(), Error);
}

}  // namespace
}  // namespace rovis::pipeline

namespace rovis::pipeline {
namespace {

// Scene 97, book 0 (4.4 cm thick): its top's right border has no contrast against the page
// edges below it, so the left view's only outline of it is "top + side face" (side 1 on the
// pages' bottom on the desk). The right view has no such outline: there the top's lateral edges
// and the vertical edges below them are not collinear. Lifted from the left view alone, with the
// height of the outline's far half correlated between the views, the top is found; without the
// lift, nowhere.
TEST(SideFaces, ATopPlusSideFaceOutlineOnlyTheLeftViewHasIsLiftedToTheTop) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const sim::StereoRender r = test::renderDesk(97);
  const sim::BookTruth& book = r.truth.books.at(0);
  const ViewResult lv = recognizeView(r.left, std::nullopt, ChainOptions{});
  const stereo::Plane desk{{0, 0, 1}, 0.0};
  const cv::Mat gl = segmentation::toGrey(r.left), gr = segmentation::toGrey(r.right);
  const Quad truth_left = project(calib.P_L, book.corners_world);
  const Quad truth_right = project(calib.P_R, book.corners_world);
  // The "top + side face" outline: corners 1 and 2 where the top's lateral lines meet the
  // pages' bottom edge (the left view's outline, to a pixel).
  const Quad outline = {cv::Point2d(335, 283), cv::Point2d(465, 318), cv::Point2d(404, 424), cv::Point2d(262, 381)};
  const auto lifted = liftLeftOutline(outline, 1, gl, gr, lv, calib, desk, 0.005, 0.4);
  ASSERT_TRUE(lifted.has_value());
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(cv::norm(lifted->ideal_left[i] - truth_left[i]), 3.0) << i << " " << lifted->ideal_left[i];
    EXPECT_LT(cv::norm(lifted->ideal_right[i] - truth_right[i]), 3.0) << i << " " << lifted->ideal_right[i];
  }
  // The top itself read as "top + side face": its side 1 lifted would lie on the cover, where
  // the box's vertical edges are not seen.
  EXPECT_FALSE(liftLeftOutline(truth_left, 1, gl, gr, lv, calib, desk, 0.005, 0.4).has_value());
  // No side k, no lift.
  EXPECT_FALSE(liftLeftOutline(outline, 4, gl, gr, lv, calib, desk, 0.005, 0.4).has_value());
  // In the chain.
  EXPECT_LT(nearestReported(r, calib, book, ChainOptions{}), 3.0);
  ChainOptions off;
  off.lift_left_only = false;
  EXPECT_GT(nearestReported(r, calib, book, off), 8.0);
}

// Scene 129, book 0: its top and the outline 8 px short of its near side tie in edge evidence,
// and the box model decides the tie (rank_tie_fraction). Another book's lifted outline (book 2,
// liftLeftOutline) ranks between the two; the tie is still decided between the two outlines
// that overlap, not between neighbours in the rank.
TEST(SideFaces, AnotherBooksOutlineBetweenTwoTiedOutlinesDoesNotDecideTheirTie) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const sim::StereoRender r = test::renderDesk(129);
  EXPECT_LT(nearestReported(r, calib, r.truth.books.at(0), ChainOptions{}), 3.0);
  EXPECT_LT(nearestReported(r, calib, r.truth.books.at(2), ChainOptions{}), 3.0);
}

}  // namespace
}  // namespace rovis::pipeline
