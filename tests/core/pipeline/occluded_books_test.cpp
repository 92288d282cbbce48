// Books partly hidden by a book lying on them (pipeline/occluded_books.h), on simulated scenes
// with exact truth.
#include <gtest/gtest.h>

#include "eval/scene_evaluation.h"
#include "pipeline/occluded_books.h"
#include "sim/desk_scene.h"

namespace rovis::pipeline {
namespace {

struct ChainRun {
  sim::StereoRender render;
  StereoResult result;
};

ChainRun run(int seed, bool find_occluded, double max_surface_beyond = ChainOptions().max_surface_beyond) {
  const sim::RigOptions rig;
  ChainOptions o;
  o.find_occluded = find_occluded;
  o.max_surface_beyond = max_surface_beyond;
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
