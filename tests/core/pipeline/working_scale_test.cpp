// The chain's working resolution (pipeline/working_scale.h): the resampling map, the
// calibration that follows it exactly, and the chain on other sensor sizes.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "camera/triangulation.h"
#include "common/error.h"
#include "eval/scene_evaluation.h"
#include "pipeline/recognition_chain.h"
#include "pipeline/working_scale.h"
#include "sim/desk_scene.h"

namespace rovis::pipeline {
namespace {

TEST(WorkingScale, IdentityAtTheWorkingWidthOrWhenOff) {
  const cv::Mat img(768, 1024, CV_8UC3, cv::Scalar(1, 2, 3));
  const WorkingScale same(img.size(), 1024);
  EXPECT_TRUE(same.identity());
  EXPECT_EQ(same.image(img).data, img.data);  // not even copied
  EXPECT_TRUE(WorkingScale({4000, 3000}, 0).identity());
  const WorkingScale half({2048, 1536}, 1024);
  EXPECT_FALSE(half.identity());
  EXPECT_EQ(half.working(), cv::Size(1024, 768));
  EXPECT_THROW(half.image(img), Error);  // not the size it was made for
  EXPECT_THROW(WorkingScale({0, 10}, 1024), Error);
  EXPECT_THROW(WorkingScale({640, 480}, -1), Error);
}

// The map is cv::resize's: a bright pixel's centre lands where A puts it.
TEST(WorkingScale, PointsFollowCvResize) {
  for (const cv::Size delivered : {cv::Size(2048, 1536), cv::Size(640, 480), cv::Size(1280, 720)}) {
    const WorkingScale ws(delivered, 1024);
    cv::Mat img(delivered, CV_32F, cv::Scalar(0));
    const cv::Point spot(delivered.width / 3, delivered.height / 4);
    cv::rectangle(img, cv::Rect(spot.x - 6, spot.y - 6, 13, 13), cv::Scalar(1), cv::FILLED);
    const cv::Mat w = ws.image(img);
    const cv::Moments mo = cv::moments(w);
    const cv::Point2d centroid(mo.m10 / mo.m00, mo.m01 / mo.m00);
    EXPECT_LT(cv::norm(centroid - ws.toWorking(cv::Point2d(spot))), 0.1) << delivered;
    const cv::Point2d p(123.25, 456.5);
    EXPECT_LT(cv::norm(ws.toDelivered(ws.toWorking(p)) - p), 1e-9);
  }
}

TEST(WorkingScale, LinesMapWithTheirPoints) {
  const WorkingScale ws({1600, 900}, 1024);  // different factors along x and y
  for (double theta : {0.0, 0.3, 1.2, CV_PI / 2, 2.5, 3.1}) {
    segmentation::Line l;
    l.theta = theta;
    l.rho = 200;
    l.votes = 77;
    const segmentation::Line d = ws.toDelivered(l);
    EXPECT_GE(d.theta, 0);
    EXPECT_LT(d.theta, CV_PI);
    EXPECT_EQ(d.votes, 77);
    for (double t : {-300.0, 0.0, 250.0}) {
      const cv::Point2d on_working = l.foot() + t * l.direction();
      EXPECT_NEAR(d.distance(ws.toDelivered(on_working)), 0.0, 1e-9) << theta << " " << t;
    }
  }
}

camera::StereoCalibration lensRig(cv::Size size) {
  sim::RigOptions rig = sim::RigOptions().withImageSize(size);
  rig.k1 = -0.08;
  return sim::rigCalibration(rig);
}

// P' = A P and K' = A K: projections, undistortion and triangulation agree with the delivered
// calibration mapped through A.
TEST(WorkingScale, CalibrationFollowsExactly) {
  const camera::StereoCalibration c = lensRig({1600, 1200});
  ASSERT_TRUE(c.lens_L.has_value());
  const WorkingScale ws(c.image_size, 1024);
  const camera::StereoCalibration w = ws.toWorking(c);
  EXPECT_NO_THROW(w.check());
  EXPECT_EQ(w.image_size, cv::Size(1024, 768));
  const cv::Vec3d X(0.7, 0.05, 0.03);
  const cv::Point2d xl = camera::StereoCalibration::project(c.P_L, X);
  const cv::Point2d xr = camera::StereoCalibration::project(c.P_R, X);
  EXPECT_LT(cv::norm(camera::StereoCalibration::project(w.P_L, X) - ws.toWorking(xl)), 1e-9);
  const auto dl = c.distortLeft({xl}), dr = c.distortRight({xr});
  const auto wl = w.undistortLeft({ws.toWorking(dl[0])});
  EXPECT_LT(cv::norm(wl[0] - ws.toWorking(xl)), 1e-6);
  const auto t = camera::triangulate(w.P_L, w.P_R, ws.toWorking(xl), ws.toWorking(xr));
  EXPECT_LT(cv::norm(t.X - X), 1e-9);
}

TEST(WorkingScale, RoiRoundTripCoversTheSameArea) {
  const WorkingScale ws({2048, 1536}, 1024);
  ImageRoi r;
  r.rect = cv::Rect(300, 200, 1201, 801);
  r.mask = cv::Mat(r.rect.size(), CV_8U, cv::Scalar(0));
  cv::circle(r.mask, {600, 400}, 350, cv::Scalar(255), cv::FILLED);
  const ImageRoi w = ws.toWorking(r);
  EXPECT_EQ(w.rect, cv::Rect(150, 100, 601, 401));
  EXPECT_NEAR(w.area(), r.area() / 4, 0.01 * r.area() / 4);
  const ImageRoi back = ws.toDelivered(w);
  EXPECT_EQ(back.rect, cv::Rect(300, 200, 1202, 802));
  EXPECT_NEAR(back.area(), r.area(), 0.01 * r.area());
  EXPECT_TRUE(back.contains({900, 600}));
  EXPECT_FALSE(back.contains({310, 210}));
}

// The chain on sensors of other sizes (same field of view): books are found where the
// delivered images show them, and an explicit ROI is checked against the delivered image.
TEST(WorkingScale, ChainOnOtherSensorSizes) {
  for (const cv::Size size : {cv::Size(2048, 1536), cv::Size(1280, 960)}) {
    const sim::RigOptions rig = sim::RigOptions().withImageSize(size);
    const sim::StereoRender r = sim::renderStereo(sim::generateScene(1), rig, {}, {}, 1);
    const camera::StereoCalibration calib = sim::rigCalibration(rig);
    const StereoResult res = recognizeStereo(r.left, r.right, calib, std::nullopt, ChainOptions{});
    eval::MatchOptions m;
    m.max_corner_px *= size.width / 1024.0;
    const eval::SceneScore s = eval::scoreScene(r.truth, res.books, m);
    EXPECT_GE(s.found, 2) << size;  // of 3; at 1024x768 this scene gives 3 found, 1 false
    EXPECT_LE(s.false_detections, 2) << size;
    ASSERT_TRUE(res.left.marker.has_value());
    EXPECT_LT(cv::norm(res.left.marker->corners[0] - r.truth.marker_left[0]), 1.5 * size.width / 1024.0);
    for (const auto& e : s.errors) EXPECT_LT(e.position_error_m, 0.015);
    // The result lives in delivered pixels.
    EXPECT_LE(res.left.roi.rect.br().x, size.width);
    for (const auto& l : res.left.segmentation.lines) EXPECT_LT(std::abs(l.rho), 1.5 * size.width + size.height);
    EXPECT_EQ(res.left.segmentation.edges.size(), res.left.roi.rect.size());
    EXPECT_THROW(recognizeStereo(r.left, r.right, calib, cv::Rect(size.width - 100, 0, 200, 200), ChainOptions{}),
                 Error);
  }
}

TEST(WorkingScale, WorkingViewForTheClosedLoop) {
  const sim::RigOptions rig = sim::RigOptions().withImageSize({2048, 1536});
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(2), rig, {}, {}, 2);
  const WorkingView w = workingView(r.left, std::nullopt, ChainOptions{});
  EXPECT_EQ(w.image.size(), cv::Size(1024, 768));
  ASSERT_TRUE(w.marker.has_value());
  EXPECT_LT(cv::norm(w.scale.toDelivered(w.marker->corners[0]) - r.truth.marker_left[0]), 3.0);
  EXPECT_LE(w.roi.rect.br().x, 1024);
  ChainOptions off;
  off.working_width_px = 0;
  EXPECT_EQ(workingView(r.left, cv::Rect(0, 0, 2000, 1500), off).roi.rect, cv::Rect(0, 0, 2000, 1500));
  off.working_width_px = 10;
  EXPECT_THROW(workingView(r.left, std::nullopt, off), Error);
}

}  // namespace
}  // namespace rovis::pipeline

namespace rovis::pipeline {
namespace {

// A wider lens (f = 650 px instead of 820) shows the books smaller: the working width follows
// the marker's apparent size, and the books are found as at the rig's own lens.
// Without the marker, the desk measured in stereo gives the scale (a marker-sized square at its
// centre): a wider lens is worked wider; the rig's own lens stays at 1024 px (inside the dead
// band). Before the desk was judged by its
// solid angle, no desk was found at all with this lens.
TEST(WorkingScaleFromTheStereoDesk, AWiderLensWithoutTheMarker) {
  sim::RigOptions wide;
  wide.focal_px = 650;
  const camera::StereoCalibration calib = sim::rigCalibration(wide);
  ChainOptions fixed;
  fixed.desk_px_per_m = 0;
  int required = 0, found_scaled = 0, found_fixed = 0;
  for (int seed = 1; seed <= 6; ++seed) {
    sim::Scene scene = sim::generateScene(static_cast<uint64_t>(seed));
    scene.desk.draw_marker = false;
    const auto r = sim::renderStereo(scene, wide, {}, {}, static_cast<uint64_t>(seed));
    const StereoResult a = recognizeStereo(r.left, r.right, calib, std::nullopt, {});
    ASSERT_TRUE(a.stereo_desk.has_value()) << seed;
    // The desk's centre lies farther than the marker would: 8-12 % wider than the lenses' ratio.
    EXPECT_GT(a.working_width_px, 1024 * 820 / 650) << seed;
    EXPECT_LT(a.working_width_px, 1.15 * 1024 * 820 / 650) << seed;
    const StereoResult b = recognizeStereo(r.left, r.right, calib, std::nullopt, fixed);
    EXPECT_EQ(b.working_width_px, 1024);
    required += eval::scoreScene(r.truth, a.books).required;
    found_scaled += eval::scoreScene(r.truth, a.books).found;
    found_fixed += eval::scoreScene(r.truth, b.books).found;
  }
  // On 40 scenes 93 / 19 found / false against 89 / 29 at 1024 px (README); on these six the
  // two are within a book of each other.
  EXPECT_GE(found_scaled + 1, found_fixed);
  EXPECT_GE(found_scaled, 0.7 * required) << found_scaled << " of " << required;
  std::printf("f = 650 px, no marker, scenes 1-6: %d of %d found scaled, %d at 1024 px\n", found_scaled, required,
              found_fixed);
  sim::Scene own = sim::generateScene(1);
  own.desk.draw_marker = false;
  const auto r = sim::renderStereo(own, sim::RigOptions(), {}, {}, 1);
  EXPECT_EQ(recognizeStereo(r.left, r.right, sim::rigCalibration(sim::RigOptions()), std::nullopt, {}).working_width_px,
            1024);
}

TEST(WorkingScaleFromTheMarker, AWiderLensIsWorkedAtTheDesksOwnScale) {
  sim::RigOptions wide;
  wide.focal_px = 650;
  const camera::StereoCalibration calib = sim::rigCalibration(wide);
  ChainOptions fixed;
  fixed.desk_px_per_m = 0;  // the working width alone
  int required = 0, found_scaled = 0, found_fixed = 0;
  for (int seed = 1; seed <= 12; ++seed) {
    const auto r = sim::renderStereo(sim::generateScene(static_cast<uint64_t>(seed)), wide, {}, {},
                                     static_cast<uint64_t>(seed));
    const int w = chainWorkingWidth(r.left, {});
    // The marker at the rig's density again (it lies off the image centre, where a wider lens
    // also foreshortens it a little more: 3-4 % wider than the focal lengths' ratio).
    EXPECT_NEAR(w, 1024 * 820 / 650, 80) << seed;
    const auto a = eval::scoreScene(r.truth, recognizeStereo(r.left, r.right, calib, std::nullopt, {}).books);
    const auto b = eval::scoreScene(r.truth, recognizeStereo(r.left, r.right, calib, std::nullopt, fixed).books);
    required += a.required;
    found_scaled += a.found;
    found_fixed += b.found;
  }
  EXPECT_GT(found_scaled, found_fixed);
  EXPECT_GE(found_scaled, 0.85 * required) << found_scaled << " of " << required;
  // The rig's own lens is within the dead band: the working width is the default.
  const auto r = sim::renderStereo(sim::generateScene(1), sim::RigOptions(), {}, {}, 1);
  EXPECT_EQ(chainWorkingWidth(r.left, {}), 1024);
  ChainOptions never;
  never.working_width_px = 0;
  EXPECT_EQ(chainWorkingWidth(r.left, never), 0);
  ChainOptions bad;
  bad.min_working_width_px = 4096;
  EXPECT_THROW(bad.check(), Error);
}

}  // namespace
}  // namespace rovis::pipeline
