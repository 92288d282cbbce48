#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "eval/scene_evaluation.h"
#include "pipeline/recognition_chain.h"
#include "pipeline/result_json.h"
#include "sim/desk_scene.h"
#include "../../support/desk_scenes.h"

namespace rovis::pipeline {
namespace {

TEST(StereoDeskChain, DesksWithoutTheMarkerGiveTheBooksAsWithIt) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  int required = 0, found_with = 0, found_without = 0, false_without = 0;
  for (int seed = 1; seed <= 6; ++seed) {
    const auto with = test::renderDesk(seed, true), without = test::renderDesk(seed, false);
    const StereoResult a = recognizeStereo(with.left, with.right, calib, std::nullopt, {});
    const StereoResult b = recognizeStereo(without.left, without.right, calib, std::nullopt, {});
    EXPECT_EQ(a.desk_source, DeskSource::kMarker);
    EXPECT_EQ(b.desk_source, DeskSource::kStereo) << seed;
    ASSERT_TRUE(b.desk_plane && b.stereo_desk);
    EXPECT_EQ(toJson(b, without.left.size(), {})["desk_source"], "stereo");
    const auto sa = eval::scoreScene(with.truth, a.books);
    const auto sb = eval::scoreScene(without.truth, b.books);
    required += sb.required;
    found_with += sa.found;
    found_without += sb.found;
    false_without += sb.false_detections;
    // Heights above the measured desk are the books' own.
    for (const auto& e : sb.errors) {
      const Book3D& book = b.books[e.detection];
      ASSERT_TRUE(book.height_above_desk_m.has_value());
      const auto& t = without.truth.books[e.truth_id];
      double truth_h = 0;
      for (const auto& X : t.corners_world) truth_h += X[2] / 4;  // desk top at Z = 0
      EXPECT_NEAR(*book.height_above_desk_m, truth_h, 0.006) << "scene " << seed;
    }
  }
  EXPECT_GE(found_without, found_with - 1);
  EXPECT_GE(found_without, 0.85 * required);
  EXPECT_LE(false_without, 3);
}

TEST(StereoDeskChain, WithoutTheStereoDeskAMarkerlessPairFailsAsThePapersChain) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const auto r = test::renderDesk(2, false);
  ChainOptions o;
  o.stereo_desk.enabled = false;
  try {
    recognizeStereo(r.left, r.right, calib, std::nullopt, o);
    FAIL() << "a pair without the marker was recognised";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotFound);
    EXPECT_NE(std::string(e.what()).find("marker"), std::string::npos) << e.what();
  }
  // With an explicit ROI it runs, without a desk plane.
  const StereoResult plain = recognizeStereo(r.left, r.right, calib, cv::Rect(100, 180, 850, 470), o);
  EXPECT_EQ(plain.desk_source, DeskSource::kNone);
  EXPECT_FALSE(plain.desk_plane.has_value());
  // The stereo desk gives that ROI its plane and homography.
  const StereoResult measured = recognizeStereo(r.left, r.right, calib, cv::Rect(100, 180, 850, 470), {});
  EXPECT_EQ(measured.desk_source, DeskSource::kStereo);
  EXPECT_TRUE(measured.desk_plane.has_value());
  EXPECT_TRUE(measured.left.roi.image_from_desk.has_value());
  EXPECT_EQ(measured.left.roi.rect, cv::Rect(100, 180, 850, 470));
}

TEST(StereoDeskChain, AMarkerSeenInOneViewOnlyFallsBackToTheStereoDesk) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions());
  const int seed = 3;
  auto r = test::renderDesk(seed, true);
  const StereoResult both = recognizeStereo(r.left, r.right, calib, std::nullopt, {});
  // Something lies on the marker in the right view: its paper is covered by a flat patch.
  std::vector<cv::Point> cover;
  const auto& m = r.truth.marker_right;
  const cv::Point2d c = (m[0] + m[1] + m[2] + m[3]) * 0.25;
  for (const auto& p : m) cover.emplace_back(cv::Point(c + (p - c) * 1.5));
  cv::fillConvexPoly(r.right, cover, cv::Scalar(60, 90, 140));
  ChainOptions paper;
  paper.stereo_desk.enabled = false;
  EXPECT_THROW(recognizeStereo(r.left, r.right, calib, std::nullopt, paper), Error);
  const StereoResult one = recognizeStereo(r.left, r.right, calib, std::nullopt, {});
  EXPECT_EQ(one.desk_source, DeskSource::kStereo);
  EXPECT_TRUE(one.left.marker.has_value());
  EXPECT_FALSE(one.right.marker.has_value());
  EXPECT_GE(eval::scoreScene(r.truth, one.books).found, eval::scoreScene(r.truth, both.books).found);
}

}  // namespace
}  // namespace rovis::pipeline
