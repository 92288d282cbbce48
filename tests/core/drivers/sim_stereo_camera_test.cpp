// The simulated stereo camera: frames at the head's pose, the render cache with fresh noise,
// light and scene changes, faults; and the marker search bringing the desk marker back into view.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "drivers/marker_search.h"
#include "drivers/sim_pan_tilt.h"
#include "drivers/sim_stereo_camera.h"
#include "pipeline/recognition_chain.h"
#include "roi/marker_roi.h"
#include "segmentation/boundary_segmentation.h"

namespace rovis::drivers {
namespace {

struct ManualClock {
  double t = 0;
  Clock clock() {
    return [this] { return t; };
  }
};

SimCameraOptions smallRig() {
  SimCameraOptions o;
  o.rig.image_size = {512, 384};
  o.rig.focal_px = 410;
  return o;
}

TEST(SimStereoCamera, FrameHasTheHeadsPoseAndItsCalibration) {
  ManualClock c;
  auto head = std::make_shared<SimPanTilt>(PanTiltLimits{}, 10, -45, c.clock());
  SimStereoCamera cam(smallRig(), head, c.clock());
  c.t = 3;
  const StereoFrame f = cam.grab();
  EXPECT_EQ(f.sequence, 1u);
  EXPECT_DOUBLE_EQ(f.timestamp_s, 3);
  EXPECT_DOUBLE_EQ(f.pan_deg, 10);
  EXPECT_DOUBLE_EQ(f.tilt_deg, -45);
  ASSERT_EQ(f.left.size(), cv::Size(512, 384));
  EXPECT_EQ(f.left.type(), CV_8UC3);
  EXPECT_EQ(f.right.size(), f.left.size());
  sim::RigOptions rig = smallRig().rig;
  rig.pan_deg = 10;
  rig.tilt_deg = -45;
  const camera::StereoCalibration expected = sim::rigCalibration(rig);
  EXPECT_LT(cv::norm(cv::Mat(f.calibration.P_L), cv::Mat(expected.P_L)), 1e-9);
  EXPECT_LT(cv::norm(cv::Mat(f.calibration.P_R), cv::Mat(expected.P_R)), 1e-9);
  EXPECT_EQ(cam.imageSize(), cv::Size(512, 384));
  EXPECT_FALSE(cam.lastTruth().books.empty());
}

TEST(SimStereoCamera, StillHeadRendersOnceAndAddsFreshNoise) {
  ManualClock c;
  SimCameraOptions o = smallRig();
  o.extra_noise_sigma = 2.0;
  SimStereoCamera cam(o, nullptr, c.clock());
  const StereoFrame a = cam.grab(), b = cam.grab();
  EXPECT_EQ(cam.renders(), 1);
  // Same picture up to noise: a mean absolute difference of about 2 * sigma / sqrt(pi).
  cv::Mat d;
  cv::absdiff(a.left, b.left, d);
  const double mean = cv::mean(d.reshape(1))[0];
  EXPECT_GT(mean, 0.5);
  EXPECT_LT(mean, 4.0);
  EXPECT_NE(a.sequence, b.sequence);
  cam.setLux(100);  // darker: a new render
  const StereoFrame dark = cam.grab();
  EXPECT_EQ(cam.renders(), 2);
  EXPECT_LT(cv::mean(dark.left)[0], cv::mean(a.left)[0] - 20);
  cam.setSceneSeed(7);
  cam.grab();
  EXPECT_EQ(cam.renders(), 3);
  EXPECT_EQ(cam.sceneSeed(), 7u);
  EXPECT_THROW(cam.setLux(0), Error);
}

TEST(SimStereoCamera, MovingHeadRendersEveryFrame) {
  ManualClock c;
  auto head = std::make_shared<SimPanTilt>(PanTiltLimits{}, 0, -50, c.clock());
  SimStereoCamera cam(smallRig(), head, c.clock());
  head->setTarget(20, -50);
  for (int i = 0; i < 3; ++i) {
    c.t += 0.1;
    EXPECT_NEAR(cam.grab().pan_deg, 6.0 * (i + 1), 1e-9);
  }
  EXPECT_EQ(cam.renders(), 3);
}

TEST(SimStereoCamera, FaultsAreKDevice) {
  ManualClock c;
  auto head = std::make_shared<SimPanTilt>(PanTiltLimits{}, 0, -50, c.clock());
  SimStereoCamera cam(smallRig(), head, c.clock());
  cam.injectFault("FireWire bus reset");
  try {
    cam.grab();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDevice);
  }
  cam.clearFault();
  head->injectFault("no power");
  try {
    cam.grab();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDevice);
    EXPECT_NE(std::string(e.what()).find("no power"), std::string::npos);
  }
  head->clearFault();
  EXPECT_NO_THROW(cam.grab());
  SimCameraOptions bad = smallRig();
  bad.extra_noise_sigma = -1;
  EXPECT_THROW(SimStereoCamera(bad, nullptr, c.clock()), Error);
}

TEST(MarkerSearch, StartsAfterMissesStepsWhenStoppedAndHoldsWhenSeen) {
  MarkerSearchOptions o;
  o.pattern = {{0, -50}, {20, -50}, {-20, -50}};
  o.lost_frames = 2;
  o.dwell_s = 0.5;
  MarkerSearch s(o);
  PanTiltState still;
  EXPECT_FALSE(s.update(false, still, 0.0));
  const auto first = s.update(false, still, 0.1);
  ASSERT_TRUE(first);
  EXPECT_EQ(*first, cv::Point2d(0, -50));
  EXPECT_TRUE(s.searching());
  PanTiltState moving;
  moving.moving = true;
  EXPECT_FALSE(s.update(false, moving, 0.2));
  EXPECT_FALSE(s.update(false, still, 0.3));  // arrived: dwell starts
  EXPECT_FALSE(s.tick(still, 0.6));
  const auto second = s.tick(still, 0.85);
  ASSERT_TRUE(second);
  EXPECT_EQ(*second, cv::Point2d(20, -50));
  EXPECT_EQ(s.waypoint(), 1);
  EXPECT_FALSE(s.update(true, still, 1.0));
  EXPECT_FALSE(s.searching());
  EXPECT_FALSE(s.tick(still, 5.0));
  o.pattern.clear();
  EXPECT_THROW(MarkerSearch{o}, Error);
}

// The head looks away from the desk; the search brings the marker back into view and the ROI
// stage finds it (full-size rig, time driven by hand).
TEST(MarkerSearch, FindsTheDeskMarkerWithTheSimulatedHead) {
  ManualClock c;
  auto head = std::make_shared<SimPanTilt>(PanTiltLimits{}, 90, -20, c.clock());
  SimCameraOptions o;
  o.extra_noise_sigma = 0;
  SimStereoCamera cam(o, head, c.clock());
  pipeline::ChainOptions chain;
  chain.desk = sim::deskGeometry(o.scene.desk);
  MarkerSearch search;
  bool found = false;
  int frames = 0;
  for (; frames < 60 && !found; ++frames) {
    const StereoFrame f = cam.grab();
    std::optional<roi::MarkerDetection> marker;
    bool seen = true;
    try {
      pipeline::findRoi(segmentation::toGrey(f.left), std::nullopt, chain, &marker);
    } catch (const Error& e) {
      ASSERT_EQ(e.code(), ErrorCode::kNotFound);
      seen = false;
    }
    if (frames == 0) {
      EXPECT_FALSE(seen) << "the marker must start out of view";
    }
    found = seen && frames > 0;
    if (auto target = search.update(seen, head->state(), c.t)) head->setTarget(target->x, target->y);
    c.t += 0.25;
  }
  EXPECT_TRUE(found) << "after " << frames << " frames";
  EXPECT_LT(std::abs(head->state().pan_deg), 60);
}

}  // namespace
}  // namespace rovis::drivers
