#include <gtest/gtest.h>

#include "eval/scene_evaluation.h"

namespace rovis::eval {
namespace {

sim::BookTruth truthBook(int id, cv::Point2d at) {
  sim::BookTruth t;
  t.id = id;
  t.corners_left = {at, at + cv::Point2d(100, 0), at + cv::Point2d(100, 80), at + cv::Point2d(0, 80)};
  t.corners_right = t.corners_left;
  for (auto& p : t.corners_right) p.x -= 90;
  t.corners_world = {cv::Vec3d(0.7, 0.1, 0.03), cv::Vec3d(0.7, -0.1, 0.03), cv::Vec3d(0.55, -0.1, 0.03),
                     cv::Vec3d(0.55, 0.1, 0.03)};
  t.centre = cv::Vec3d(0.625, 0, 0.03);
  return t;
}

pipeline::Book3D detected(const sim::BookTruth& t, cv::Point2d shift, cv::Vec3d offset) {
  pipeline::Book3D b;
  b.corners_left = t.corners_left;
  for (auto& p : b.corners_left) p += shift;
  b.corners_world = t.corners_world;
  for (auto& X : b.corners_world) X += offset;
  b.frame = objectFrame(b.corners_world);
  return b;
}

TEST(SceneEvaluation, FoundFalseAndErrors) {
  sim::SceneTruth truth;
  truth.books = {truthBook(0, {100, 100}), truthBook(1, {400, 100}), truthBook(2, {700, 100})};
  truth.books[2].occluded_left = 0.4;  // need not be found
  const auto a = detected(truth.books[0], {2, -1}, {0.003, 0, 0});
  const auto ghost = detected(truth.books[1], {40, 0}, {0, 0, 0});  // 40 px off: false
  const auto c = detected(truth.books[2], {0, 0}, {0, 0, 0});       // an excused book, found
  const SceneScore s = scoreScene(truth, {a, ghost, c});
  EXPECT_EQ(s.required, 2);
  EXPECT_EQ(s.found, 1);
  EXPECT_EQ(s.detections, 3);
  EXPECT_EQ(s.false_detections, 1);
  ASSERT_EQ(s.errors.size(), 2u);
  EXPECT_NEAR(s.errors[0].position_error_m, 0.003, 1e-9);
  EXPECT_NEAR(s.errors[0].psi_error_deg, 0.0, 1e-9);
}

TEST(SceneEvaluation, DiagnosisNamesTheStage) {
  sim::SceneTruth truth;
  truth.books = {truthBook(0, {100, 100}), truthBook(1, {400, 100}), truthBook(2, {700, 100})};
  pipeline::StereoResult res;
  // Book 0: found. Book 1: a candidate that the classifier rejected. Book 2: nothing at all.
  res.books = {detected(truth.books[0], {1, 0}, {0, 0, 0})};
  features::Candidate c;
  c.corners = truth.books[1].corners_left;
  res.left.candidates = {c};
  const auto d = diagnoseScene(truth, res);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].loss, Loss::kFound);
  EXPECT_EQ(d[1].loss, Loss::kNotClassified);
  EXPECT_EQ(d[2].loss, Loss::kNoCandidate);
  // Classified in the left view only, then in both views but not reported.
  pipeline::Book2D b;
  b.corners = truth.books[1].corners_left;
  res.left.positives = {b};
  EXPECT_EQ(diagnoseScene(truth, res)[1].loss, Loss::kNoRightOutline);
  b.corners = truth.books[1].corners_right;
  res.right.positives = {b};
  EXPECT_EQ(diagnoseScene(truth, res)[1].loss, Loss::kNotSelected);
}

pipeline::Book3D outline(const Quad& q) {
  pipeline::Book3D b;
  b.corners_left = q;
  return b;
}

Quad rect(double x, double y, double w, double h) { return {{{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}}; }

TEST(SceneEvaluation, FalseDetectionsAreNamed) {
  sim::SceneTruth truth;
  truth.books = {truthBook(0, {100, 100}), truthBook(1, {400, 100})};  // 100 x 80 px each
  const std::vector<pipeline::Book3D> det = {
      outline(truth.books[0].corners_left),  // found
      outline(rect(101, 100, 100, 80)),      // a second detection of book 0 (1 px off)
      outline(rect(420, 100, 80, 80)),       // book 1 with its left side 20 px in: 80 % of it
      outline(rect(130, 120, 40, 30)),       // a printed frame inside book 0
      outline(rect(390, 95, 130, 100)),      // book 1 and its surroundings
      outline(rect(460, 140, 60, 60)),       // 44 % of it on book 1
      outline(rect(700, 400, 50, 50)),       // on no book
      outline(rect(405, 100, 95, 80))};      // 5 px off: still book 1's match, not false
  const SceneScore s = scoreScene(truth, det);
  const auto f = diagnoseFalseDetections(truth, det);
  ASSERT_EQ(static_cast<int>(f.size()), s.false_detections);
  ASSERT_EQ(f.size(), 6u);
  EXPECT_EQ(f[0].detection, 1);
  EXPECT_EQ(f[0].kind, FalseKind::kDuplicate);
  EXPECT_EQ(f[1].kind, FalseKind::kInsideBook);  // 80 % of book 1: below the 85 % of an outline
  EXPECT_EQ(f[1].truth_id, 1);
  EXPECT_NEAR(f[1].of_book, 0.8, 1e-6);
  EXPECT_NEAR(f[1].on_book, 1.0, 1e-6);
  EXPECT_EQ(f[2].kind, FalseKind::kInsideBook);
  EXPECT_EQ(f[2].truth_id, 0);
  EXPECT_EQ(f[3].kind, FalseKind::kAroundBook);
  EXPECT_EQ(f[4].kind, FalseKind::kPartlyBook);
  EXPECT_EQ(f[5].kind, FalseKind::kNoBook);
  EXPECT_EQ(f[5].truth_id, -1);
  // One side 10 px off on a larger book: the outline with a side off.
  const auto g = diagnoseFalseDetections(truth, {outline(rect(100, 100, 90, 80))});
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].kind, FalseKind::kOffBorder);
  for (FalseKind k : {FalseKind::kDuplicate, FalseKind::kOffBorder, FalseKind::kInsideBook,
                      FalseKind::kAroundBook, FalseKind::kPartlyBook, FalseKind::kNoBook})
    EXPECT_STRNE(falseKindName(k), "?");
}

}  // namespace
}  // namespace rovis::eval
