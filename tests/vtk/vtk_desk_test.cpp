// The chain on scenes drawn by a second renderer (VTK, tests/support/vtk_desk): the check that
// it is not fitted to core/sim's images. Runs under X (run_under_x.sh).
#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>

#include "common/error.h"
#include "eval/scene_evaluation.h"
#include "vtk_desk/vtk_desk_renderer.h"

namespace rovis::testing {
namespace {

VtkDeskRenderer& renderer() {
  static VtkDeskRenderer r;  // one OpenGL context for the whole run
  return r;
}

// The renderer's camera is the rig's calibration: the marker OpenCV finds in both images lies
// where P_L and P_R put the simulator's marker corners.
TEST(VtkDesk, ItsCamerasAreTheRigsCalibration) {
  const sim::Scene scene = sim::generateScene(3);
  const VtkStereoRender r = renderer().render(scene, sim::RigOptions{}, VtkRenderOptions{}, 3);
  ASSERT_EQ(r.left.size(), cv::Size(1024, 768));
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  for (int view = 0; view < 2; ++view) {
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(view ? r.right : r.left, dict, corners, ids, params);
    ASSERT_EQ(ids.size(), 1u) << "view " << view;
    EXPECT_EQ(ids[0], 0);
    const auto& truth = view ? r.truth.marker_right : r.truth.marker_left;
    // Each corner within a pixel; their mean within 0.15 px. The corners come out about 0.5 px
    // inside the truth, all four alike: blur in linear light and gamma encoding move a black-white
    // edge's middle grey into the black (a real camera's images do the same); an error in the
    // camera's placement or principal point would move all four one way instead.
    cv::Point2d mean(0, 0);
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d d = cv::Point2d(corners[0][k]) - truth[k];
      EXPECT_LT(cv::norm(d), 1.0) << "view " << view << " corner " << k;
      mean += 0.25 * d;
    }
    EXPECT_LT(cv::norm(mean), 0.15) << "view " << view << ": " << mean;
  }
}

// Scenes 1-8 at 500 lx (open loop, default options): measured 16 / 18 found, 1 of 18 false,
// 1.26 mm, 0.17 degrees (rovis_vtk_scenes --scenes 8); the bounds leave room for another Mesa's
// rounding.
TEST(VtkDesk, TheChainFindsTheBooksAnotherRendererDraws) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions{});
  int required = 0, found = 0, detections = 0, falses = 0, matched = 0;
  double sum_pos = 0, sum_psi = 0;
  for (int s = 1; s <= 8; ++s) {
    const VtkStereoRender r =
        renderer().render(sim::generateScene(s), sim::RigOptions{}, VtkRenderOptions{}, s);
    const pipeline::StereoResult res =
        pipeline::recognizeStereo(r.left, r.right, calib, std::nullopt, pipeline::ChainOptions{});
    const eval::SceneScore sc = eval::scoreScene(r.truth, res.books);
    required += sc.required;
    found += sc.found;
    detections += sc.detections;
    falses += sc.false_detections;
    for (const auto& e : sc.errors) {
      sum_pos += e.position_error_m;
      sum_psi += e.psi_error_deg;
      ++matched;
    }
  }
  ASSERT_GT(required, 15);
  EXPECT_GE(found, 0.8 * required) << found << " of " << required;
  EXPECT_LE(falses, 0.1 * detections) << falses << " of " << detections;
  ASSERT_GT(matched, 0);
  EXPECT_LT(1000 * sum_pos / matched, 3.0);
  EXPECT_LT(sum_psi / matched, 1.0);
}

// Scene 13: an outline along the far and near borders of two books side by side, across the desk
// between them, won the selection over both books' own outlines; the dense heights then dropped
// it (the desk shows inside it) and neither book was reported. The selection now runs again
// without it: both books are found.
TEST(VtkDesk, AnOutlineAcrossTheDeskDoesNotTakeTwoBooksPlaces) {
  const sim::Scene scene = sim::generateScene(13);
  const VtkStereoRender r = renderer().render(scene, sim::RigOptions{}, VtkRenderOptions{}, 13);
  const pipeline::StereoResult res =
      pipeline::recognizeStereo(r.left, r.right, sim::rigCalibration(sim::RigOptions{}),
                                std::nullopt, pipeline::ChainOptions{});
  int found = 0;
  for (const auto& d : eval::diagnoseScene(r.truth, res))
    if ((d.truth_id == 2 || d.truth_id == 3) && d.loss == eval::Loss::kFound) ++found;
  EXPECT_EQ(found, 2);
  EXPECT_EQ(eval::scoreScene(r.truth, res.books).false_detections, 0);
}

// Scenes 68 and 69: a frame printed a few pixels inside the cover, whose low-contrast border
// (a blue-grey cover on a grey desk) lost to the frame's outer edge on two adjacent sides; the
// outline with a side off was reported. The band between lies at the top's level over both
// sides, and the outline is widened to the border (ChainOptions::widen_two_sides).
TEST(VtkDesk, ACoversPrintedFrameOnTwoSidesIsWidenedToTheBorder) {
  const camera::StereoCalibration calib = sim::rigCalibration(sim::RigOptions{});
  pipeline::ChainOptions one_side;
  one_side.widen_two_sides = false;
  for (const int s : {68, 69}) {
    const VtkStereoRender r =
        renderer().render(sim::generateScene(s), sim::RigOptions{}, VtkRenderOptions{}, s);
    const eval::SceneScore with = eval::scoreScene(
        r.truth, pipeline::recognizeStereo(r.left, r.right, calib, std::nullopt, pipeline::ChainOptions{}).books);
    const eval::SceneScore without =
        eval::scoreScene(r.truth, pipeline::recognizeStereo(r.left, r.right, calib, std::nullopt, one_side).books);
    EXPECT_EQ(with.found, without.found + 1) << s;
    EXPECT_EQ(with.false_detections + 1, without.false_detections) << s;
  }
}

TEST(VtkDesk, BadOptionsAreRefused) {
  VtkRenderOptions o;
  o.lux = -1;
  EXPECT_THROW(o.check(), Error);
  o = {};
  o.jpeg_quality = 101;
  EXPECT_THROW(o.check(), Error);
  sim::RigOptions rig;
  rig.k1 = -0.1;  // a pinhole renderer cannot draw lens distortion
  EXPECT_THROW(renderer().render(sim::generateScene(1), rig, VtkRenderOptions{}), Error);
}

}  // namespace
}  // namespace rovis::testing
