#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "eval/scene_evaluation.h"
#include "pipeline/book_selection.h"
#include "pipeline/level_surfaces.h"
#include "segmentation/boundary_segmentation.h"
#include "sim/desk_scene.h"
#include "stereo/height_map.h"
#include "../../support/desk_scenes.h"

namespace rovis::pipeline {
namespace {

cv::Vec3d lineThrough(const cv::Point2d& a, const cv::Point2d& b) {
  return cv::Vec3d(a.x, a.y, 1).cross(cv::Vec3d(b.x, b.y, 1));
}
cv::Point2d meet(const cv::Vec3d& l1, const cv::Vec3d& l2) {
  const cv::Vec3d h = l1.cross(l2);
  return {h[0] / h[2], h[1] / h[2]};
}

// Books found and false detections of the chain with options o on simulated scene `seed`.
eval::SceneScore chainScore(uint64_t seed, const ChainOptions& o) {
  const sim::RigOptions rig;
  const auto r = sim::renderStereo(sim::generateScene(seed), rig, {}, {}, seed);
  return eval::scoreScene(r.truth, recognizeStereo(r.left, r.right, sim::rigCalibration(rig), std::nullopt, o).books);
}

// The chain's books with options o on render r (the simulated rig).
std::vector<Book3D> chainBooks(const sim::StereoRender& r, const ChainOptions& o) {
  return recognizeStereo(r.left, r.right, sim::rigCalibration(sim::RigOptions()), std::nullopt, o)
      .books;
}

// How many of `books` have their frame's origin within max_m of `centre`.
int detectionsNear(const std::vector<Book3D>& books, const cv::Vec3d& centre, double max_m) {
  int n = 0;
  for (const Book3D& b : books) n += cv::norm(b.frame.origin - centre) < max_m;
  return n;
}

// Whether the chain with options o reports truth book `book` of render r (corners within 8 px,
// the evaluation's "found").
bool chainFinds(const sim::StereoRender& r, size_t book, const ChainOptions& o) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  for (const Book3D& b : recognizeStereo(r.left, r.right, calib, std::nullopt, o).books)
    if (maxCornerDistance(b.corners_left, r.truth.books.at(book).corners_left) < 8.0) return true;
  return false;
}

// A view whose only edges are the segment a-b (1 px wide, gradient across it).
ViewResult viewWithEdge(cv::Size size, const std::optional<std::pair<cv::Point2d, cv::Point2d>>& seg) {
  ViewResult v;
  v.roi.rect = cv::Rect(0, 0, size.width, size.height);
  v.segmentation.roi = v.roi;
  v.segmentation.edges = cv::Mat::zeros(size, CV_8U);
  v.segmentation.dx = cv::Mat::zeros(size, CV_16S);
  v.segmentation.dy = cv::Mat::zeros(size, CV_16S);
  if (seg) {
    const auto [a, b] = *seg;
    const cv::Point2d d = (b - a) / cv::norm(b - a);
    cv::line(v.segmentation.edges, a, b, 255, 1);
    v.segmentation.dx.setTo(static_cast<short>(std::lround(-d.y * 200)), v.segmentation.edges);
    v.segmentation.dy.setTo(static_cast<short>(std::lround(d.x * 200)), v.segmentation.edges);
  }
  return v;
}

// A book top 15 mm above the desk; in the left view its near side lies on the bottom edge of the
// front face (the border had no line), in the right view it is right. The repair takes the near
// side from the right view through the top's plane, where the left view's edges back it.
TEST(RepairOneSide, TakesTheWrongSideFromTheOtherView) {
  const camera::StereoCalibration calib = sim::rigCalibration({});
  const stereo::Plane desk{cv::Vec3d(0, 0, 1), 0.0};
  const double h = 0.015;
  const Corners3 top = {cv::Vec3d(0.8, 0.07, h), {0.8, -0.07, h}, {0.6, -0.07, h}, {0.6, 0.07, h}};
  Quad L, R;
  for (int k = 0; k < 4; ++k) {
    L[k] = camera::StereoCalibration::project(calib.P_L, top[k]);
    R[k] = camera::StereoCalibration::project(calib.P_R, top[k]);
  }
  // Side 2 (corners 2-3, x = 0.6, nearest the cameras) on the front face's bottom edge.
  const cv::Vec3d down(0, 0, h);
  const cv::Vec3d wrong = lineThrough(camera::StereoCalibration::project(calib.P_L, top[2] - down),
                                      camera::StereoCalibration::project(calib.P_L, top[3] - down));
  Quad bad = L;
  bad[2] = meet(wrong, lineThrough(L[1], L[2]));
  bad[3] = meet(wrong, lineThrough(L[3], L[0]));
  ASSERT_GT(cv::norm(bad[2] - L[2]), 3.0);  // the wrong side is well off

  const cv::Matx33d F = calib.fundamental();
  ChainOptions o;
  // As it is, the pair fails the 3D shape checks.
  EXPECT_FALSE(stereo::triangulateBook(calib, F, bad, R, o.stereo).has_value());

  const ViewResult lv = viewWithEdge(calib.image_size, std::make_pair(L[2], L[3]));
  const ViewResult rv = viewWithEdge(calib.image_size, std::nullopt);
  const auto rep = repairOneSide(bad, R, lv, rv, calib, F, desk, o, o.repair_max_shift_px);
  ASSERT_TRUE(rep.has_value());
  EXPECT_EQ(rep->view, 0);
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT(cv::norm(rep->ideal_left[k] - L[k]), 0.3) << k;
    EXPECT_LT(cv::norm(rep->ideal_right[k] - R[k]), 1e-9) << k;
  }
  const auto book = stereo::triangulateBook(calib, F, rep->ideal_left, rep->ideal_right, o.stereo);
  ASSERT_TRUE(book.has_value());
  for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(book->corners_world[k] - top[k]), 0.002) << k;

  // No edge where the side would go, but the wrong side lies where the front face's bottom
  // would be below it: the top's border has no contrast against its face in this view (a spine
  // of the cover's colour in daylight), and the box model is the evidence. Repaired all the same.
  const auto unbacked = repairOneSide(bad, R, rv, rv, calib, F, desk, o, o.repair_max_shift_px);
  ASSERT_TRUE(unbacked.has_value());
  for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(unbacked->ideal_left[k] - L[k]), 0.3) << k;
  // A wrong side anywhere else (half as far again below the top's edge) needs the edges.
  const cv::Vec3d lower = lineThrough(camera::StereoCalibration::project(calib.P_L, top[2] - 1.5 * down),
                                      camera::StereoCalibration::project(calib.P_L, top[3] - 1.5 * down));
  Quad worse = L;
  worse[2] = meet(lower, lineThrough(L[1], L[2]));
  worse[3] = meet(lower, lineThrough(L[3], L[0]));
  EXPECT_FALSE(repairOneSide(worse, R, rv, rv, calib, F, desk, o, o.repair_max_shift_px).has_value());
  EXPECT_TRUE(repairOneSide(worse, R, lv, rv, calib, F, desk, o, o.repair_max_shift_px).has_value());
  // Switched off.
  o.repair_max_shift_px = 0;
  EXPECT_FALSE(repairOneSide(bad, R, lv, rv, calib, F, desk, o, o.repair_max_shift_px).has_value());
}

// Scenes 24, 40 and 75: a book's left and right outlines fit a rectangle in 3D, but one side a
// few pixels off in one view (the right outline on the pages' face, a thin book's end) puts a
// corner below the desk's book height or tilts the top past max_tilt_deg. The match was dropped
// and the book lost; the one-side repair of misshapen pairs now repairs it too.
TEST(MatchOutlines, APairThatCannotLieOnTheDeskIsRepairedLikeAMisshapenOne) {
  ChainOptions with, without;
  without.repair_implausible_max_shift_px = 0;
  for (const uint64_t seed : {24u, 40u, 75u}) {
    const auto a = chainScore(seed, with);
    const auto b = chainScore(seed, without);
    EXPECT_EQ(a.found, b.found + 1) << seed;
    EXPECT_LE(a.false_detections, b.false_detections) << seed;
  }
  ChainOptions bad;
  bad.repair_implausible_max_shift_px = -1;
  EXPECT_THROW(bad.check(), Error);
  bad = ChainOptions();
  bad.repair_implausible_max_tilt_deg = -1;
  EXPECT_THROW(bad.check(), Error);
}

// Scene 290: book 0's dark cover has no contrast against its dark spine, and both views outline
// "top + side face" there (the spine's bottom on the desk, 7-8 px out on the left, 4-5 px on
// the right): two corners triangulate onto the desk and the pair fails the rectangle, the repair
// too, and an outline on the cover's title line was reported instead. The lift of that side to
// the other corners' height finds the book.
TEST(MatchOutlines, APairWhoseTwoCornersLieOnTheDeskIsLiftedToItsTop) {
  const sim::StereoRender r = test::renderDesk(290);
  const sim::BookTruth& t = r.truth.books.at(0);
  ChainOptions no_lift;
  no_lift.lift_failed_pairs = false;
  const auto with = chainBooks(r, ChainOptions()), without = chainBooks(r, no_lift);
  auto near = [&](const std::vector<Book3D>& books) { return detectionsNear(books, t.centre, 0.003); };
  EXPECT_EQ(near(without), 0);
  EXPECT_EQ(near(with), 1);
  const auto a = eval::scoreScene(r.truth, with), b = eval::scoreScene(r.truth, without);
  EXPECT_EQ(a.found, b.found + 1);
  EXPECT_EQ(a.false_detections, b.false_detections - 1);
  EXPECT_EQ(a.false_detections, 0);
}

// Scene 93: book 3 has a dark-navy band printed along its spine side, beside its dark-navy spine
// face, both without texture: the dense heights run from the top's level down to the desk across
// band and face, and the outline on the band's inner edge was reported (a cover part). The
// outline out to the cover board's edge (4-5 px down the face, 6 mm below the top by its own
// stereo) has a face bottom clearly seen below it, the band's outline much less: widened now.
TEST(WidenToLevelBands, OverASeenFaceWhereTheBoxModelPrefersTheOuterOutline) {
  const sim::StereoRender r = test::renderDesk(93);
  const sim::BookTruth& t = r.truth.books.at(3);
  ChainOptions not_over;
  not_over.widen_over_seen_faces = false;
  const auto with = chainBooks(r, ChainOptions()), without = chainBooks(r, not_over);
  // 4.0 mm off: its side on the board's edge, 4-5 px beyond the border.
  auto near = [&](const std::vector<Book3D>& books) { return detectionsNear(books, t.centre, 0.006); };
  EXPECT_EQ(near(without), 0);
  EXPECT_EQ(near(with), 1);
  const auto a = eval::scoreScene(r.truth, with), b = eval::scoreScene(r.truth, without);
  EXPECT_EQ(a.found, b.found + 1);
  EXPECT_EQ(a.false_detections, 0);
  EXPECT_EQ(b.false_detections, 1);
}

// Scenes 34 and 49: a printed line parallel to a border inside the cover gave an outline that
// tied with the cover's on edge evidence and was reported instead of the book. With the nested
// near-tie rule the cover comes first. The heights, which now widen such an outline to the
// cover's too (BandAtLevel below), are off in both runs: this is the rule alone.
TEST(SelectBooks, TheCoverBeforeAnOutlineWithASideOnItsPrint) {
  ChainOptions with, without;
  with.height_map.enabled = false;
  without.height_map.enabled = false;
  without.nested_tie_fraction = 0;
  for (const uint64_t seed : {34u, 49u}) {
    const auto a = chainScore(seed, with);
    const auto b = chainScore(seed, without);
    EXPECT_EQ(a.found, b.found + 1) << seed;
    EXPECT_EQ(a.false_detections, b.false_detections - 1) << seed;
  }
  ChainOptions bad;
  bad.nested_tie_fraction = 1.0;
  EXPECT_THROW(bad.check(), Error);
}

// Each book on its own: beyond its borders lies the desk or its side faces; cut in half across
// its long sides, the half has the other half of its cover beyond the cut.
TEST(SurfaceBeyond, TheCoverRunsOnBeyondAPartButNotBeyondTheBook) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  int books = 0;
  for (int seed : {2, 3, 4, 6, 8}) {
    const sim::StereoRender r = test::renderDesk(seed);
    const cv::Mat gl = segmentation::toGrey(r.left), gr = segmentation::toGrey(r.right);
    const stereo::HeightMap map(gl, gr, calib, stereo::Plane{cv::Vec3d(0, 0, 1), 0.0},
                                cv::Rect(0, 0, gl.cols, gl.rows), stereo::HeightMapOptions());
    for (const sim::BookTruth& b : r.truth.books) {
      if (b.occluded_left > 0.02) continue;  // the other half may be hidden
      const Quad& q = b.corners_left;
      EXPECT_LT(surfaceBeyond(map, q, 0.006), 0.65) << "scene " << seed << " book " << b.id;
      const bool long01 = cv::norm(q[1] - q[0]) > cv::norm(q[2] - q[1]);
      const Quad half = long01 ? Quad{q[0], 0.5 * (q[0] + q[1]), 0.5 * (q[3] + q[2]), q[3]}
                               : Quad{q[0], q[1], 0.5 * (q[1] + q[2]), 0.5 * (q[0] + q[3])};
      EXPECT_GT(surfaceBeyond(map, half, 0.006), 0.88) << "scene " << seed << " book " << b.id;
      ++books;
    }
  }
  EXPECT_GE(books, 10);
}

// Scene 100's lower book: a cover with a dark block at one end, whose whole outline the chain
// does not find (a weak border), while the block's is a clean rectangle on the cover.
TEST(SurfaceBeyond, AChosenPartOfACoverIsNoBook) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const sim::StereoRender r = test::renderDesk(100);
  ChainOptions o;
  o.max_surface_beyond = 1.0;
  const StereoResult kept = recognizeStereo(r.left, r.right, calib, std::nullopt, o);
  const StereoResult checked = recognizeStereo(r.left, r.right, calib, std::nullopt, ChainOptions());
  const eval::SceneScore without = eval::scoreScene(r.truth, kept.books);
  const eval::SceneScore with = eval::scoreScene(r.truth, checked.books);
  EXPECT_TRUE(kept.dropped_parts_left.empty());
  // The part is reported as dropped, where it lay: inside the lower book's top.
  ASSERT_EQ(checked.dropped_parts_left.size(), 1u);
  EXPECT_GT(overlapFraction(checked.dropped_parts_left[0], r.truth.books.at(1).corners_left), 0.95);
  EXPECT_EQ(without.false_detections, 1);
  EXPECT_EQ(with.false_detections, 0);
  EXPECT_EQ(with.found, without.found);
  EXPECT_EQ(with.found, 1);
  // Options out of range are refused.
  o.max_surface_beyond = 0;
  EXPECT_THROW(o.check(), Error);
  o.max_surface_beyond = 1.5;
  EXPECT_THROW(o.check(), Error);
}

// Scene 14, book 3 carries a spine band of the spine's colour 18 mm wide along its near side
// (corners 2 and 3). The band between the band's inner edge and the true border lies mostly at
// the top's level (two thirds of it here: the matcher blurs the border, which faces the camera);
// the band from the true border outwards as far again hardly at all (side face, desk).
TEST(BandAtLevel, ASpineBandIsPartOfTheTopWhatLiesBeyondItsBorderIsNot) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const sim::StereoRender r = test::renderDesk(14);
  const cv::Mat gl = segmentation::toGrey(r.left), gr = segmentation::toGrey(r.right);
  const stereo::HeightMap map(gl, gr, calib, stereo::Plane{cv::Vec3d(0, 0, 1), 0.0},
                              cv::Rect(0, 0, gl.cols, gl.rows), stereo::HeightMapOptions());
  const sim::BookTruth& b = r.truth.books.at(3);
  const Corners3& T = b.corners_world;
  auto project = [&](const Corners3& X) {
    Quad q;
    for (int i = 0; i < 4; ++i) q[i] = camera::StereoCalibration::project(calib.P_L, X[i]);
    return q;
  };
  auto nearSideMoved = [&](double m) {  // m > 0: inwards
    Corners3 P = T;
    const cv::Vec3d in = (T[1] - T[2]) / cv::norm(T[1] - T[2]);
    P[2] += in * m;
    P[3] += in * m;
    return project(P);
  };
  const Quad top = project(T), part = nearSideMoved(0.018), beyond = nearSideMoved(-0.018);
  const std::optional<double> h = interiorHeight(map, part);
  ASSERT_TRUE(h);
  EXPECT_NEAR(*h, T[0][2], 0.004);
  const int side = oneSideMovedOut(part, top);
  ASSERT_EQ(side, 2);
  const LevelBand band = bandAtLevel(map, part, top, side, *h, 0.006);
  EXPECT_GT(band.width_px, 10.0);
  EXPECT_GT(band.level, 0.6);
  ASSERT_EQ(oneSideMovedOut(top, beyond), 2);
  const LevelBand outside = bandAtLevel(map, top, beyond, 2, *h, 0.006);
  EXPECT_LT(outside.level, 0.2) << outside.level;
  // Nothing to measure outside the matched region.
  Quad away = top;
  for (auto& p : away) p += cv::Point2d(3000, 0);
  EXPECT_FALSE(interiorHeight(map, away));
}

// Scenes 29 and 74 have one book each. Scene 29's cover ends in a light strip beyond a dark
// label, and the outline with its side on the label's edge won the selection on edge evidence;
// scene 74's cover has a purple band along the purple spine, whose border the right view does
// not see at all, so the outline out to the border had no right partner. Either way the heights
// put the band at the chosen outline's level, and the outline out to the border is taken
// (widenToLevelBands in cover_parts.cpp: in scene 29 a matched outline, in scene 74 the
// left one with its right corners from the chosen outline's plane). Without the heights the
// inner outline is reported.
TEST(BandAtLevel, TheChainTakesTheOutlineOutToTheBorder) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  ChainOptions off;
  off.height_map.enabled = false;
  for (const int seed : {29, 74}) {
    const sim::StereoRender r = test::renderDesk(seed);
    const StereoResult res = recognizeStereo(r.left, r.right, calib, std::nullopt, ChainOptions());
    const eval::SceneScore with = eval::scoreScene(r.truth, res.books);
    const eval::SceneScore without = eval::scoreScene(r.truth, recognizeStereo(r.left, r.right, calib, std::nullopt, off).books);
    EXPECT_EQ(with.found, 1) << seed;
    EXPECT_EQ(with.false_detections, 0) << seed;
    EXPECT_EQ(without.found, 0) << seed;
    EXPECT_EQ(without.false_detections, 1) << seed;
    // Where it lies: the right corners, in scene 74 from the plane, within 3 px of the truth, the
    // position within 5 mm.
    ASSERT_EQ(res.books.size(), 1u) << seed;
    EXPECT_LT(maxCornerDistance(res.books[0].corners_right, r.truth.books[0].corners_right), 3.0) << seed;
    EXPECT_LT(cv::norm(res.books[0].frame.origin - r.truth.books[0].centre), 0.005) << seed;
  }
}

// Scene 45: book 4 has a band along its left side that the right camera does not see against
// the spine; the outline out to the border comes from the left view (as in scene 74 above). The
// desk showed inside another outline, so the selection ran a second round, whose dense heights,
// matched over the region of that round's outlines, put the band at the top's level over 0.84 of
// it (the first round's: 0.87; the gate is 0.85): the inner outline was reported, a side off.
// The later rounds now judge on the first round's heights where they cover their outlines.
TEST(BandAtLevel, LaterSelectionRoundsJudgeTheBandOnTheFirstRoundsHeights) {
  const sim::RigOptions rig;
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(45), rig, {}, {}, 45);
  const StereoResult res = recognizeStereo(r.left, r.right, sim::rigCalibration(rig), std::nullopt, ChainOptions());
  const eval::SceneScore score = eval::scoreScene(r.truth, res.books);
  EXPECT_EQ(score.found, 5);
  EXPECT_EQ(score.false_detections, 0);
  bool book4 = false;
  for (const Book3D& b : res.books)
    if (maxCornerDistance(b.corners_left, r.truth.books.at(4).corners_left) < 3.0) {
      book4 = true;
      EXPECT_LT(cv::norm(b.frame.origin - r.truth.books.at(4).centre), 0.005);
    }
  EXPECT_TRUE(book4);
}

// Seeds 101-200, scenes 133 and 150: a book whose near face (page edges, grey) the camera sees,
// and the outline "top + side face" down to that face's bottom, which ranks first on edge
// evidence. Its near corners lie on the desk, so it has no level top and the selection compares
// it with the top on their corners; the top's corner heights put its face's bottom 8 px above
// the outline's (scene 150: a 14 px face), beyond side_face_match_px, and the outline was
// reported, a side off. The top's level height predicts that bottom within 2 px.
TEST(SelectBooks, ATopAndItsFaceAreExplainedByTheTopsLevelHeight) {
  ChainOptions off;
  off.face_from_level_top = false;
  for (const uint64_t seed : {133, 150}) {
    const eval::SceneScore with = chainScore(seed, ChainOptions());
    const eval::SceneScore without = chainScore(seed, off);
    EXPECT_EQ(with.found, without.found + 1) << seed;
    EXPECT_EQ(with.false_detections, 0) << seed;
    EXPECT_EQ(without.false_detections, 1) << seed;
  }
}

// Seeds 201-300, scene 208, book 4: a book lying on another, with a dark band along its right
// side, whose face the camera does not see. The left view's outline out to the border was taken
// for "top + side face" (it is one only as the lift makes it), and it overlaps the book below,
// which the selection had let the chosen outline overlap as a stack: both kept it out, and the
// inner outline was reported, 20 px short. The band lies at the top's level over all of it.
TEST(BandAtLevel, ABookOnABookIsWidenedToItsBorderBeyondASideWhoseFaceIsNotSeen) {
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(208), {}, {}, {}, 208);
  EXPECT_TRUE(chainFinds(r, 4, ChainOptions()));
  ChainOptions no_face;
  no_face.widen_unseen_face_outlines = false;
  EXPECT_FALSE(chainFinds(r, 4, no_face));
  ChainOptions no_stack;
  no_stack.widen_over_stacks = false;
  EXPECT_FALSE(chainFinds(r, 4, no_stack));
}

// Seeds 201-300, scene 236: two books side by side at the desk's far end, their far and near
// sides in line. The outline joining them across the 30 px gap ranks first on edge evidence,
// and the dense heights see too little desk inside it to drop it; it displaced both books, and
// book 0 was reported cut in half. Each of its sides runs along a side of one of the two books'
// own outlines, which explain their side faces far better (book 1's 0.99 against 0.21).
TEST(SelectBooks, AnOutlineJoiningTwoBooksIsNoBook) {
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(236), {}, {}, {}, 236);
  EXPECT_TRUE(chainFinds(r, 0, ChainOptions()));
  ChainOptions off;
  off.drop_two_book_outlines = false;
  EXPECT_FALSE(chainFinds(r, 0, off));
}

// Seeds 101-200, scene 130, book 0: an ochre band printed along the cover's far side, against
// wood of nearly its colour. The outline out to the border is matched in both views, but the
// dense heights put the band at the top's level over only 0.42 of it (a 2.6 cm book: 1-2 px of
// the height map's disparity above the desk). Stereo measures the outer side itself at 27.0 mm,
// the tops at 25.9 and 27.0: the band's border lies on the top, and no face can end there, since
// the camera does not see the face below the far side.
TEST(BandAtLevel, AFarBandIsTakenWhereStereoPutsItsBorderOnTheTop) {
  const sim::RigOptions rig;
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(130), rig, {}, {}, 130);
  const camera::StereoCalibration calib = sim::rigCalibration(rig);
  ChainOptions off;
  off.widen_by_side_height = false;
  const StereoResult res = recognizeStereo(r.left, r.right, calib, std::nullopt, ChainOptions());
  const eval::SceneScore with = eval::scoreScene(r.truth, res.books);
  const eval::SceneScore without =
      eval::scoreScene(r.truth, recognizeStereo(r.left, r.right, calib, std::nullopt, off).books);
  EXPECT_EQ(with.found, without.found + 1);
  EXPECT_EQ(with.false_detections + 1, without.false_detections);
  bool book0 = false;
  for (const Book3D& b : res.books)
    if (maxCornerDistance(b.corners_left, r.truth.books.at(0).corners_left) < 3.0) {
      book0 = true;
      EXPECT_LT(cv::norm(b.frame.origin - r.truth.books.at(0).centre), 0.005);
    }
  EXPECT_TRUE(book0);
}

// Scene 13: the far borders of books 2 and 3 lie in line, and an outline joining the two books
// across the desk between them (and one from book 2's side to book 0) won the selection. The
// dense heights see the desk inside them: 53 and 27 % of their interiors lie far below their tops,
// against none of a book's. The default (more than 30 %) drops the first, and the selection then
// runs again without it, which no longer chooses the second; a stricter 20 % drops both in the
// first round (it also dropped books of low-light pairs, whose dark covers' heights run down in
// streaks). Book 2 itself stays lost (the selection chooses against it in both rounds).
TEST(SurfaceBeyond, AnOutlineWithTheDeskInsideIsNoBook) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const sim::StereoRender r = test::renderDesk(13);
  ChainOptions off, strict;
  off.max_interior_below = 1;
  strict.max_interior_below = 0.2;
  auto score = [&](const ChainOptions& o) {
    return eval::scoreScene(r.truth, recognizeStereo(r.left, r.right, calib, std::nullopt, o).books);
  };
  const eval::SceneScore with = score(ChainOptions()), without = score(off), stricter = score(strict);
  EXPECT_EQ(with.found, without.found);
  EXPECT_EQ(stricter.found, without.found);
  EXPECT_EQ(without.false_detections, 2);
  EXPECT_EQ(with.false_detections, 0);  // 1 before the second selection round
  EXPECT_EQ(stricter.false_detections, 0);
  ChainOptions bad;
  bad.max_interior_below = 0;
  EXPECT_THROW(bad.check(), Error);
}

// Scene 72 in full window daylight: book 0's spine has the cover's colour and is lit as brightly,
// so in the left view the top's border along it has no edge and the outline runs down the spine
// to the desk; the right camera sees the spine edge-on and the top's border. The pair fails the
// 3D shape and is repaired from the right view because the left side lies where the spine's
// bottom would be (RepairOneSide above).
TEST(RepairOneSide, ASpineOfTheCoversColourInDaylight) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  sim::Scene scene = sim::generateScene(72);
  sim::Illumination light;
  light.lux = 500;
  light.daylight_fraction = 1.0;
  const sim::StereoRender r = sim::renderStereo(scene, sim::RigOptions(), light, {}, 72);
  const StereoResult res = recognizeStereo(r.left, r.right, calib, std::nullopt, ChainOptions());
  const sim::BookTruth& spine = r.truth.books[0];
  double nearest = 1e9;
  const Book3D* found = nullptr;
  for (const Book3D& b : res.books) {
    const double d = maxCornerDistance(b.corners_left, spine.corners_left);
    if (d < nearest) nearest = d, found = &b;
  }
  ASSERT_NE(found, nullptr);
  EXPECT_LT(nearest, 2.0);
  EXPECT_LT(cv::norm(found->frame.origin - spine.centre), 0.003);
  EXPECT_EQ(eval::scoreScene(r.truth, res.books).false_detections, 0);
}

// Window daylight casts a book's shadow in front of it: the desk below "top + front face" then has
// an edge too, and the box model's side-face evidence no longer tells that outline from the top.
// Stereo does: its near side is the face's bottom, on the desk in 3D (sideLineHeight). Scenes 23,
// 25 and 28 in full daylight, the book whose outline ran down its pages to the desk.
TEST(SelectBooks, AnOutlineDownASideFaceToTheDeskIsNoTopInDaylight) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  ChainOptions off;
  off.side_line_min_sin = 2;  // no side is ever measured
  for (const auto& [seed, id] : {std::pair{23, 3}, {25, 0}, {28, 1}}) {
    sim::Illumination light;
    light.lux = 500;
    light.daylight_fraction = 1.0;
    const sim::StereoRender r = sim::renderStereo(sim::generateScene(seed), sim::RigOptions(), light, {}, seed);
    auto nearest = [&](const ChainOptions& o) {
      double best = 1e9;
      for (const Book3D& b : recognizeStereo(r.left, r.right, calib, std::nullopt, o).books)
        best = std::min(best, maxCornerDistance(b.corners_left, r.truth.books.at(id).corners_left));
      return best;
    };
    // Found (8 px): scene 25's outline down the face is lifted to the top from its far corners'
    // height (4.6 px) now that the shadow does not stop the lift, the others are the tops' own.
    EXPECT_LT(nearest(ChainOptions()), seed == 25 ? 5.0 : 2.0) << seed;
    EXPECT_GT(nearest(off), 8.0) << seed;
  }
}
// Scenes 22, 61 and 63: one book's outline matched at two heights (two right partners, or two
// variants of the outline 6 mm and more apart in height), 70-90 % of the smaller one overlapping
// in the left image, was taken for a book lying on a book: one false detection in each scene,
// and each time a book that lost the selection to the pair. Overlapping that much they are one
// book (ChainOptions::max_stack_overlap).
TEST(SelectBooks, ABookMatchedAtTwoHeightsIsNoStack) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  int found_strict = 0, false_strict = 0, found_loose = 0, false_loose = 0;
  for (int seed : {22, 61, 63}) {
    const sim::StereoRender r = test::renderDesk(seed);
    // Without the repair of tilted flat covers (levelFlatCover), which takes scene 63's book
    // back from the pair under the rule before as well, and without the nested tie by the
    // outer side's stereo height and the widening over stacks, which take one of the loose
    // rule's books back each: this rule alone.
    ChainOptions strict;
    strict.flat_cover_max_tilt_deg = 90;
    strict.nested_tie_by_height = false;
    strict.widen_over_stacks = false;
    ChainOptions loose = strict;
    loose.max_stack_overlap = 0.9;  // the rule before
    const eval::SceneScore a =
        eval::scoreScene(r.truth, recognizeStereo(r.left, r.right, calib, std::nullopt, strict).books);
    const eval::SceneScore b =
        eval::scoreScene(r.truth, recognizeStereo(r.left, r.right, calib, std::nullopt, loose).books);
    found_strict += a.found;
    false_strict += a.false_detections;
    found_loose += b.found;
    false_loose += b.false_detections;
  }
  EXPECT_EQ(false_strict, 0);
  EXPECT_EQ(false_loose, 3);
  EXPECT_EQ(found_strict, found_loose + 3);
  ChainOptions bad;
  bad.max_stack_overlap = 0;
  EXPECT_THROW(bad.check(), Error);
  bad.max_stack_overlap = 1.5;
  EXPECT_THROW(bad.check(), Error);
}

// Scene 118: one book's top lies a pixel or two off in one view along a side face's outer
// edge, its corners triangulate too low, and its box then explains its side faces worse than
// the "top + side face" outline around it does, which was reported (a book's outline with a side
// off). From the height of the level plane that carries the cover onto the right view
// (ChainOptions::selection_level_grid) the top wins and is reported. (Also VTK scene 95, book 2,
// where the top's corners lie 13 mm below its 26.)
TEST(SelectBooks, SideFacesFromTheTopsLevelHeight) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  for (const int seed : {118}) {
    const sim::StereoRender r = test::renderDesk(seed);
    ChainOptions corners;
    corners.selection_level_grid = 0;
    const auto from_corners = recognizeStereo(r.left, r.right, calib, std::nullopt, corners).books;
    const eval::SceneScore a = eval::scoreScene(r.truth, from_corners);
    const eval::SceneScore level =
        eval::scoreScene(r.truth, recognizeStereo(r.left, r.right, calib, std::nullopt, ChainOptions()).books);
    EXPECT_EQ(level.found, a.found + 1) << seed;
    EXPECT_EQ(level.false_detections, 0) << seed;
    ASSERT_EQ(a.false_detections, 1) << seed;
    const auto kinds = eval::diagnoseFalseDetections(r.truth, from_corners);
    ASSERT_EQ(kinds.size(), 1u) << seed;
    EXPECT_EQ(kinds[0].kind, eval::FalseKind::kOffBorder) << seed;
  }
  ChainOptions bad;
  for (const int grid : {-1, 1, 3, 101}) {
    bad.selection_level_grid = grid;
    EXPECT_THROW(bad.check(), Error) << grid;
  }
  bad.selection_level_grid = 0;
  EXPECT_NO_THROW(bad.check());
}

// Scene 12, book 1: a blue spine band printed along the cover's left side, the side whose face
// the camera sees. The outline without the band ranks a little above the cover's (the band's
// inner edge is as strong as the border). Stereo puts the border beyond the band at the top's
// height, and a face down to it would be far taller than the book: the band is cover, and the
// whole top is reported.
TEST(SelectBooks, ABandAlongASideFacingTheCameraIsPartOfTheTopWhereStereoSaysSo) {
  ChainOptions without;
  without.nested_tie_by_height = false;
  const eval::SceneScore a = chainScore(12, without);
  const eval::SceneScore b = chainScore(12, ChainOptions());
  EXPECT_EQ(b.found, a.found + 1);
  EXPECT_EQ(b.false_detections + 1, a.false_detections);
  EXPECT_EQ(b.false_detections, 0);
  ChainOptions bad;
  bad.nested_tie_face_factor = 0;
  EXPECT_THROW(bad.check(), Error);
  bad = ChainOptions();
  bad.nested_tie_min_area = 0.9;
  EXPECT_THROW(bad.check(), Error);
  bad.nested_tie_min_area = 0;
  EXPECT_THROW(bad.check(), Error);
}

// The outline with two adjacent sides moved out (a printed frame's outer edge inside the cover):
// which sides, and not one side, inward moves or a shifted copy.
TEST(TwoSidesMovedOut, TheSidesBetweenTheCornersThatSlide) {
  const Quad inner = {cv::Point2d(100, 100), cv::Point2d(200, 104), cv::Point2d(197, 164), cv::Point2d(97, 160)};
  // Right (1) and bottom (2) out by about 6 px: corner 0 stays, 1 slides along the top, 3 along
  // the left side, 2 moves out across.
  auto along = [](cv::Point2d a, cv::Point2d b, double t) { return a + (b - a) * t; };
  Quad outer = {inner[0], along(inner[0], inner[1], 1.06), cv::Point2d(0, 0), along(inner[0], inner[3], 1.1)};
  // Corner 2 where the moved right and bottom sides meet (each parallel to inner's).
  auto meet = [](cv::Point2d p, cv::Point2d d, cv::Point2d q, cv::Point2d e) {
    const double t = ((q - p).x * e.y - (q - p).y * e.x) / (d.x * e.y - d.y * e.x);
    return p + d * t;
  };
  outer[2] = meet(outer[1], inner[2] - inner[1], outer[3], inner[2] - inner[3]);
  EXPECT_EQ(twoSidesMovedOut(inner, outer), 1);
  EXPECT_EQ(oneSideMovedOut(inner, outer), -1);
  // The same outline with its corners numbered from another one: the sides follow the inner's.
  const Quad rotated = {outer[2], outer[3], outer[0], outer[1]};
  EXPECT_EQ(twoSidesMovedOut(inner, rotated), 1);
  // Moved in, not out; one side only; the whole outline shifted.
  EXPECT_EQ(twoSidesMovedOut(outer, inner), -1);
  Quad one = inner;
  one[1] = along(inner[0], inner[1], 1.06);
  one[2] = along(inner[3], inner[2], 1.06);
  EXPECT_EQ(twoSidesMovedOut(inner, one), -1);
  Quad shifted = inner;
  for (auto& p : shifted) p += cv::Point2d(6, 6);
  EXPECT_EQ(twoSidesMovedOut(inner, shifted), -1);
}

}  // namespace
}  // namespace rovis::pipeline
