// Without a desk plane (an explicit ROI on a desk that cannot be measured), an outline whose
// surface runs on beyond its sides at its own level is no book (cover_parts.cpp,
// dropCoverParts): a print on a flat surface. On simulated desks it keeps every book found and
// drops sheets and cover parts; on OpenCV's real stereo chessboard pairs it drops the blocks of
// squares that were reported as books.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "camera/chessboard_calibration.h"
#include "eval/scene_evaluation.h"
#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"
#include "../../support/opencv_sample.h"

namespace rovis::pipeline {
namespace {

ChainOptions noDesk() {
  ChainOptions o;
  o.stereo_desk.enabled = false;  // with an explicit ROI: no desk plane at all
  return o;
}

TEST(NoDeskPlane, PrintsOnAFlatSurfaceAreNoBooks) {
  const sim::RigOptions rig;
  const auto calib = sim::rigCalibration(rig);
  ChainOptions before = noDesk();
  before.max_surface_beyond = 1.0;  // the test off
  int found_before = 0, found = 0, false_before = 0, falses = 0;
  for (int s = 1; s <= 8; ++s) {
    sim::Scene scene = sim::generateScene(static_cast<uint64_t>(s));
    scene.desk.draw_marker = false;
    const auto r = sim::renderStereo(scene, rig, {}, {}, static_cast<uint64_t>(s));
    const cv::Rect whole(0, 0, r.left.cols, r.left.rows);
    const auto a = recognizeStereo(r.left, r.right, calib, whole, before);
    const auto b = recognizeStereo(r.left, r.right, calib, whole, noDesk());
    ASSERT_FALSE(b.desk_plane.has_value());
    const auto sa = eval::scoreScene(r.truth, a.books, {}), sb = eval::scoreScene(r.truth, b.books, {});
    found_before += sa.found, found += sb.found;
    false_before += sa.false_detections, falses += sb.false_detections;
    EXPECT_GE(sb.found, sa.found) << "scene " << s;
  }
  EXPECT_GE(found, found_before);
  EXPECT_LT(falses, false_before);
  std::printf("no desk plane, scenes 1-8: found %d / false %d, without the test %d / %d\n", found, falses,
              found_before, false_before);
}

TEST(NoDeskPlane, NoBooksOnRealChessboardPairs) {
  const std::vector<camera::ChessboardPair> pairs = test::openCvStereoSample();
  if (pairs.empty()) GTEST_SKIP() << "shared test data not found at " << test::openCvStereoSampleDir();
  camera::ChessboardOptions co;
  co.fix_aspect_ratio = true;
  const camera::StereoCalibration calib = camera::calibrateChessboard(pairs, co).calib;
  int books = 0, before = 0;
  ChainOptions off = noDesk();
  off.max_surface_beyond = 1.0;
  for (size_t i = 1; i <= 4; ++i) {  // pairs 02-05: no desk measurable, the whole image as ROI
    cv::Mat l, r;
    cv::cvtColor(pairs[i].left, l, cv::COLOR_GRAY2BGR);
    cv::cvtColor(pairs[i].right, r, cv::COLOR_GRAY2BGR);
    const cv::Rect whole(0, 0, l.cols, l.rows);
    books += static_cast<int>(recognizeStereo(l, r, calib, whole, noDesk()).books.size());
    before += static_cast<int>(recognizeStereo(l, r, calib, whole, off).books.size());
  }
  EXPECT_GE(before, 10);  // the blocks of squares, without the test
  EXPECT_LE(books, 1);
}

}  // namespace
}  // namespace rovis::pipeline
