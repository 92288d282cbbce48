// Books partly hidden by a book lying on them (pipeline/occluded_books.h), on simulated scenes
// with exact truth.
#include <cmath>

#include <gtest/gtest.h>

#include "common/error.h"
#include "eval/scene_evaluation.h"
#include "pipeline/occluded_books.h"
#include "sim/desk_scene.h"

namespace rovis::pipeline {
namespace {

struct ChainRun {
  sim::StereoRender render;
  StereoResult result;
};

ChainRun run(int seed, bool find_occluded, double max_surface_beyond = ChainOptions().max_surface_beyond,
             double max_covered = ChainOptions().max_covered,
             double side_line_min_sin = ChainOptions().side_line_min_sin,
             double max_interior_below = ChainOptions().max_interior_below,
             double max_stack_overlap = ChainOptions().max_stack_overlap) {
  const sim::RigOptions rig;
  ChainOptions o;
  o.max_stack_overlap = max_stack_overlap;
  o.side_line_min_sin = side_line_min_sin;
  o.max_interior_below = max_interior_below;
  o.find_occluded = find_occluded;
  o.max_surface_beyond = max_surface_beyond;
  o.max_covered = max_covered;
  ChainRun r{sim::renderStereo(sim::generateScene(seed), rig, {}, {}, seed), {}};
  r.result =
      recognizeStereo(r.render.left, r.render.right, sim::rigCalibration(rig), std::nullopt, o);
  return r;
}

// The detection within 3 px of the book's left corners, or nullptr.
const Book3D* detectionOf(const ChainRun& r, int book) {
  for (const auto& b : r.result.books)
    if (maxCornerDistance(b.corners_left, r.render.truth.books.at(book).corners_left) < 3.0)
      return &b;
  return nullptr;
}

// Scene 58: book 1 lies under another book that hides 28 % of its top, most of one end (no
// Hough line there) and one corner.
TEST(OccludedBooks, TheHiddenEndOfABookUnderAnother) {
  const ChainRun before = run(58, false);
  const sim::BookTruth& t = before.render.truth.books.at(1);
  ASSERT_GT(t.occluded_left, 0.2);
  ASSERT_LT(t.occluded_left, 0.3);
  EXPECT_EQ(detectionOf(before, 1), nullptr);
  const ChainRun after = run(58, true);
  const Book3D* b = detectionOf(after, 1);
  ASSERT_NE(b, nullptr);
  EXPECT_LT(cv::norm(b->frame.origin - t.centre), 0.005);
  // The book on top is still there, and nothing else was lost.
  EXPECT_GE(eval::scoreScene(after.render.truth, after.result.books).found,
            eval::scoreScene(before.render.truth, before.result.books).found + 1);
}

// Scene 18: the seen part of a cover (stopping where the book on it begins) was taken for the
// book; the whole book replaces it. (The part alone is dropped by the height map as well, since
// the cover runs on beyond it: it is kept here to see the replacement.)
TEST(OccludedBooks, TheWholeBookReplacesItsSeenPart) {
  const ChainRun before = run(18, false, 1.0);
  EXPECT_EQ(detectionOf(before, 0), nullptr);
  const auto false_before = eval::diagnoseFalseDetections(before.render.truth, before.result.books);
  ASSERT_EQ(false_before.size(), 1u);
  EXPECT_EQ(false_before[0].kind, eval::FalseKind::kInsideBook);
  EXPECT_EQ(false_before[0].truth_id, 0);
  const ChainRun after = run(18, true, 1.0);
  EXPECT_NE(detectionOf(after, 0), nullptr);
  EXPECT_TRUE(eval::diagnoseFalseDetections(after.render.truth, after.result.books).empty());
  EXPECT_EQ(after.result.books.size(), before.result.books.size());
  // With the height map: no part without the search, the whole book with it.
  const ChainRun part_dropped = run(18, false);
  EXPECT_TRUE(eval::diagnoseFalseDetections(part_dropped.render.truth, part_dropped.result.books).empty());
  EXPECT_EQ(part_dropped.result.books.size(), before.result.books.size() - 1);
  const ChainRun both = run(18, true);
  EXPECT_NE(detectionOf(both, 0), nullptr);
  EXPECT_TRUE(eval::diagnoseFalseDetections(both.render.truth, both.result.books).empty());
}

// Scene 263: book 0 lies under a thick book that hides 29 % of it. Its seen part, the cover
// between the book on it and its near border, was reported (63 % of the whole top's area); the
// search finds the whole top, which replaces the part only where a part may be that large
// (ChainOptions::max_part_area 0.8; with 0.6 the part stayed).
TEST(OccludedBooks, ASeenPartOfTwoThirdsIsReplacedByTheWholeBook) {
  const sim::RigOptions rig;
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(263), rig, {}, {}, 263);
  const sim::BookTruth& t = r.truth.books.at(0);
  ASSERT_GT(t.occluded_left, 0.25);
  ASSERT_LT(t.occluded_left, 0.3);
  auto chain = [&](double max_part_area) {
    ChainOptions o;
    o.max_part_area = max_part_area;
    ChainRun c{r, recognizeStereo(r.left, r.right, sim::rigCalibration(rig), std::nullopt, o)};
    return c;
  };
  const ChainRun small = chain(0.6);
  EXPECT_EQ(detectionOf(small, 0), nullptr);
  const auto false_small = eval::diagnoseFalseDetections(small.render.truth, small.result.books);
  ASSERT_EQ(false_small.size(), 1u);
  EXPECT_EQ(false_small[0].kind, eval::FalseKind::kInsideBook);
  EXPECT_EQ(false_small[0].truth_id, 0);
  const ChainRun large = chain(ChainOptions().max_part_area);
  const Book3D* b = detectionOf(large, 0);
  ASSERT_NE(b, nullptr);
  // 8.9 mm: the plane that correlates the seen part of the cover tilts it (its corners alone,
  // --no-cover-plane, put it 1.7 mm off; docs/paper-notes.md, seventeenth session).
  EXPECT_LT(cv::norm(b->frame.origin - t.centre), 0.010);
  EXPECT_TRUE(b->under_another);
  EXPECT_TRUE(eval::diagnoseFalseDetections(large.render.truth, large.result.books).empty());
  EXPECT_EQ(large.result.books.size(), small.result.books.size());
  ChainOptions bad;
  for (const double v : {0.0, -0.1, 1.5}) {
    bad.max_part_area = v;
    EXPECT_THROW(bad.check(), Error) << v;
  }
}

// Scene 31: book 0 lies under book 1, which hides 28 % of it. Its seen part was chosen first (a
// false detection "inside a book"), and its right outline has one side on the side face past
// the cover, 6-7 px beyond the whole book's right outline: with the 4 px of the other chosen
// books it counted as an occluder of that outline, which then failed. As a possible seen part
// (a higher book lies against it, no lower one) it is a part within 10 px; the best-correlating
// right partner cannot lie on the desk even repaired, the other one can; and the seen part,
// lower than the whole top, is replaced by it.
TEST(OccludedBooks, ASeenPartWhoseRightOutlineIsASideFaceOff) {
  const sim::RigOptions rig;
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(31), rig, {}, {}, 31);
  const sim::BookTruth& t = r.truth.books.at(0);
  ASSERT_GT(t.occluded_left, 0.25);
  ASSERT_LT(t.occluded_left, 0.3);
  auto chain = [&](double tolerance) {
    ChainOptions o;
    o.seen_part_tolerance_px = tolerance;
    return recognizeStereo(r.left, r.right, sim::rigCalibration(rig), std::nullopt, o);
  };
  auto near = [&](const StereoResult& res) {
    int n = 0;
    for (const auto& b : res.books) n += cv::norm(b.frame.origin - t.centre) < 0.005;
    return n;
  };
  const StereoResult narrow = chain(4.0);
  EXPECT_EQ(near(narrow), 0);
  const auto false_narrow = eval::diagnoseFalseDetections(r.truth, narrow.books);
  ASSERT_EQ(false_narrow.size(), 1u);
  EXPECT_EQ(false_narrow[0].kind, eval::FalseKind::kInsideBook);
  EXPECT_EQ(false_narrow[0].truth_id, 0);
  const StereoResult wide = chain(ChainOptions().seen_part_tolerance_px);
  EXPECT_EQ(near(wide), 1);
  EXPECT_TRUE(eval::diagnoseFalseDetections(r.truth, wide.books).empty());
  EXPECT_EQ(eval::scoreScene(r.truth, wide.books).found, 5);
  EXPECT_EQ(wide.books.size(), narrow.books.size());
  ChainOptions bad;
  for (const double v : {3.0, -1.0, 60.0, std::nan("")}) {
    bad.seen_part_tolerance_px = v;
    EXPECT_THROW(bad.check(), Error) << v;
  }
}

// The operator must know that a book lies under another before the arm fetches it.
TEST(OccludedBooks, ABookUnderAnotherIsMarked) {
  // Scene 58: book 2 lies on book 1; books 0, 3 and 4 lie on the desk on their own.
  const ChainRun r = run(58, true);
  ASSERT_TRUE(r.render.truth.books.at(2).stacked);
  const Book3D* low = detectionOf(r, 1);
  ASSERT_NE(low, nullptr);
  EXPECT_TRUE(low->under_another);
  for (const int alone : {0, 2, 3, 4}) {
    const Book3D* b = detectionOf(r, alone);
    ASSERT_NE(b, nullptr) << alone;
    EXPECT_FALSE(b->under_another) << alone;
  }
}

TEST(OccludedBooks, UnderAnotherFromFootprintsAndHeights) {
  const stereo::Plane desk{{0, 0, 1}, 0.0};
  auto book = [](double x, double y, double z) {
    Book3D b;
    b.corners_world = {cv::Vec3d(x, y, z), cv::Vec3d(x + 0.2, y, z), cv::Vec3d(x + 0.2, y + 0.15, z),
                       cv::Vec3d(x, y + 0.15, z)};
    return b;
  };
  std::vector<Book3D> books = {book(0, 0, 0.03), book(0.1, 0.05, 0.06), book(0.5, 0, 0.09)};
  markBooksUnderOthers(&books, desk, 0.006);
  EXPECT_TRUE(books[0].under_another);   // the second one lies across it
  EXPECT_FALSE(books[1].under_another);  // the third is higher but beside it
  EXPECT_FALSE(books[2].under_another);
  // Side by side at nearly the same height: neither is under the other.
  books = {book(0, 0, 0.03), book(0.1, 0.05, 0.034)};
  markBooksUnderOthers(&books, desk, 0.006);
  EXPECT_FALSE(books[0].under_another);
  EXPECT_FALSE(books[1].under_another);
}

// Scene 45: an outline joining the borders of book 2 and a neighbour lies across book 2, 1.6 cm
// above it, over three quarters of its top. The left view sees book 2's cover there. The dense
// heights also see book 2's top far below that outline inside it (ChainOptions::
// max_interior_below), off in both runs here: this is the stack rule alone.
TEST(ImpossibleStacks, AnOutlineAcrossABookIsNoBookLyingOnIt) {
  const ChainOptions d;
  const ChainRun off = run(45, true, d.max_surface_beyond, 1.0, d.side_line_min_sin, 1.0);
  ASSERT_NE(detectionOf(off, 2), nullptr);
  const auto false_off = eval::diagnoseFalseDetections(off.render.truth, off.result.books);
  ASSERT_EQ(false_off.size(), 1u);
  EXPECT_EQ(false_off[0].kind, eval::FalseKind::kPartlyBook);
  const ChainRun on = run(45, true, d.max_surface_beyond, d.max_covered, d.side_line_min_sin, 1.0);
  EXPECT_NE(detectionOf(on, 2), nullptr);
  EXPECT_TRUE(eval::diagnoseFalseDetections(on.render.truth, on.result.books).empty());
  EXPECT_EQ(on.result.books.size() + 1, off.result.books.size());
}

// Scene 169: under the outline of book 3's cover without its spine band, an outline over the band
// and most of the cover 2.4 cm lower was taken for a book below. The left view sees the cover
// there at its own height. Since the selection measures the outlines' sides in 3D
// (ChainOptions::side_line_drop) that outline no longer reaches the stack rule (2 false detections
// either way), nor since the selection takes outlines overlapping by more than 70 % for one book
// (ChainOptions::max_stack_overlap): this is the stack rule alone, with the side lines not
// measured and the selection's old 90 % bound in both runs.
TEST(ImpossibleStacks, APartOfABookTakenForOneBelowIsDropped) {
  const double interior = ChainOptions().max_interior_below;
  const ChainRun off = run(169, true, ChainOptions().max_surface_beyond, 1.0, 2.0, interior, 0.9);
  const ChainRun on = run(169, true, ChainOptions().max_surface_beyond, ChainOptions().max_covered,
                          2.0, interior, 0.9);
  const auto score_off = eval::scoreScene(off.render.truth, off.result.books);
  const auto score_on = eval::scoreScene(on.render.truth, on.result.books);
  EXPECT_EQ(score_on.found, score_off.found);
  EXPECT_EQ(score_on.false_detections + 1, score_off.false_detections);
  int under_off = 0, under_on = 0;
  for (const auto& b : off.result.books) under_off += b.under_another;
  for (const auto& b : on.result.books) under_on += b.under_another;
  EXPECT_EQ(under_on + 1, under_off);
}

// Without dense heights to tell, the lower of two books that cannot both lie so goes; a book
// covered less, or one beside the other, stays.
TEST(ImpossibleStacks, FromFootprintsAndHeights) {
  const stereo::Plane desk{{0, 0, 1}, 0.0};
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  auto match = [](double x, double y, double z) {
    StereoMatch m;
    m.book.corners_world = {cv::Vec3d(x, y, z), cv::Vec3d(x + 0.2, y, z),
                            cv::Vec3d(x + 0.2, y + 0.15, z), cv::Vec3d(x, y + 0.15, z)};
    m.height = z;
    return m;
  };
  // 0.7 of the lower top covered.
  std::vector<StereoMatch> kept = {match(0, 0, 0.03), match(0.06, 0, 0.06), match(0.5, 0, 0.09)};
  dropImpossibleStacks(&kept, desk, nullptr, calib, 0.006, 0.6);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_DOUBLE_EQ(*kept[0].height, 0.06);
  EXPECT_DOUBLE_EQ(*kept[1].height, 0.09);
  // 0.5 covered: both stay.
  kept = {match(0, 0, 0.03), match(0.1, 0, 0.06)};
  dropImpossibleStacks(&kept, desk, nullptr, calib, 0.006, 0.6);
  EXPECT_EQ(kept.size(), 2u);
  // Nearly the same height: one lies beside the other, not on it.
  kept = {match(0, 0, 0.03), match(0.02, 0, 0.034)};
  dropImpossibleStacks(&kept, desk, nullptr, calib, 0.006, 0.6);
  EXPECT_EQ(kept.size(), 2u);
  // Two lower books under one: each judged on its own.
  kept = {match(0, 0, 0.03), match(0.01, 0.01, 0.09), match(0.02, 0, 0.02)};
  dropImpossibleStacks(&kept, desk, nullptr, calib, 0.006, 0.6);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_DOUBLE_EQ(*kept[0].height, 0.09);
}

TEST(OccludedBooks, OccludersMarkEachBoxAsItsBit) {
  const ChainRun r = run(13, true);
  ASSERT_TRUE(r.result.desk_plane.has_value());
  std::vector<StereoMatch> books(2);
  const Corners3& top = r.render.truth.books.at(0).corners_world;
  for (auto& m : books) m.book.corners_world = top;
  books[0].outline_left = r.render.truth.books.at(0).corners_left;
  books[1].outline_left = r.render.truth.books.at(0).corners_left;
  books[0].image_right = books[1].image_right = r.render.truth.books.at(0).corners_right;
  const sim::RigOptions rig;
  const auto occ = occluders(books, r.result.left, sim::rigCalibration(rig), *r.result.desk_plane,
                             r.result.left.roi, true, 0, 1.0);
  ASSERT_EQ(occ.outlines.size(), 2u);
  ASSERT_EQ(occ.labels.size(), r.result.left.roi.rect.size());
  // The top's centre carries both bits; the box reaches below the top (its side faces).
  const cv::Point2d c = cornerMean(r.render.truth.books.at(0).corners_left) -
                        cv::Point2d(r.result.left.roi.rect.tl());
  EXPECT_EQ(occ.labels.at<uchar>(cv::Point(c)), 3);
  const int top_px = static_cast<int>(area(r.render.truth.books.at(0).corners_left));
  EXPECT_GT(cv::countNonZero(occ.labels), top_px * 1.05);
}

}  // namespace
}  // namespace rovis::pipeline
