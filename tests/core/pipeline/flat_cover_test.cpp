// A chosen top whose cover is too flat to correlate keeps its corners' depth; one side on the
// wrong line in one view then tilts it (ChainOptions::flat_cover_max_tilt_deg, levelFlatCover).
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "eval/evaluation.h"
#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"

namespace rovis::pipeline {
namespace {

// Pair 11 of a 60-pair sweep over 15-60 lx (19.6 lx, a quarter daylight), at the thresholds the
// closed loop chose there (T_H 19, T_HG 31): "River Theory", dark and noisy, too flat for the
// cover plane. Its right outline's near side lies on another line, the corners' top tilts by 7-9
// degrees and is 2.5 cm off. The one-side repair through the level plane puts it within a few
// millimetres; without it (90 degrees: never) it stays off.
TEST(FlatCover, ATiltedTopWhoseCoverCannotBeCorrelatedIsRepairedToLieLevel) {
  eval::SweepOptions sw;
  sw.pairs = 60;
  sw.min_lux = 15;
  sw.max_lux = 60;
  const auto specs = eval::makeSweep(sw);
  const eval::PairSpec& p = specs.at(11);
  const sim::RigOptions rig;
  const camera::StereoCalibration calib = sim::rigCalibration(rig);
  const sim::Scene scene = sim::generateScene(p.scene_seed, eval::sweepSceneOptions(sw));
  const sim::StereoRender r = sim::renderStereo(scene, rig, p.light, {}, p.noise_seed);
  const sim::BookTruth* river = nullptr;
  for (const auto& b : r.truth.books)
    if (b.title == "River Theory") river = &b;
  ASSERT_NE(river, nullptr);
  ChainOptions o;
  o.boundary.canny_high = 19;
  o.boundary.hough_threshold = 31;
  auto error_mm = [&](const ChainOptions& opt, double* tilt_deg) {
    double best = 1e9;
    for (const Book3D& b : recognizeStereo(r.left, r.right, calib, std::nullopt, opt).books) {
      if (maxCornerDistance(b.corners_left, river->corners_left) > 8) continue;
      best = cv::norm(b.frame.origin - river->centre) * 1000;
      const cv::Matx33d& R = b.frame.R;
      *tilt_deg = std::acos(std::min(1.0, std::abs(R(2, 2)))) * 180 / CV_PI;  // desk: world Z = 0
    }
    return best;
  };
  double tilt = 0, tilt_off = 0;
  EXPECT_LT(error_mm(o, &tilt), 8.0);
  EXPECT_LT(tilt, 2.0);
  ChainOptions off = o;
  off.flat_cover_max_tilt_deg = 90;
  const double e_off = error_mm(off, &tilt_off);
  EXPECT_GT(e_off, 15.0);
  EXPECT_LT(e_off, 1e9);  // found, only off
  EXPECT_GT(tilt_off, 5.0);
  ChainOptions bad = o;
  bad.flat_cover_max_tilt_deg = -1;
  EXPECT_THROW(bad.check(), Error);
}

}  // namespace
}  // namespace rovis::pipeline
