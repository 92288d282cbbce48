// The live camera driver (drivers/capture_stereo_camera.h) on video files written here with
// OpenCV's own MJPEG writer: what a V4L2 device or a stream delivers goes through the same code.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <fstream>

#include "common/error.h"
#include "drivers/capture_stereo_camera.h"
#include "eval/scene_evaluation.h"
#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"
#include "../../support/temp_dir.h"
#include "../../support/video.h"

namespace rovis::drivers {
namespace {

void writeVideo(const std::string& path, const std::vector<cv::Mat>& frames) {
  ASSERT_TRUE(test::writeMjpeg(path, frames)) << path;
}

double meanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3;
}

struct Recording {
  std::vector<cv::Mat> left, right;
  std::vector<sim::SceneTruth> truth;
};

Recording simulated(int pairs) {
  Recording r;
  for (int seed = 1; seed <= pairs; ++seed) {
    const auto s = sim::renderStereo(sim::generateScene(seed), {}, {}, {}, seed);
    r.left.push_back(s.left);
    r.right.push_back(s.right);
    r.truth.push_back(s.truth);
  }
  return r;
}

// The recording as two files in `dir`, left.avi and right.avi, and the options that open them.
CaptureOptions twoFiles(const test::TempDir& dir, const Recording& rec) {
  CaptureOptions o;
  o.left = dir.file("left.avi");
  o.right = dir.file("right.avi");
  writeVideo(o.left, rec.left);
  writeVideo(o.right, rec.right);
  return o;
}

// A clock that moves by hand.
Clock fakeClock(double* t) {
  return [t] { return *t += 0.01; };
}

TEST(CaptureStereoCamera, TwoSourcesDeliverThePairsInOrder) {
  test::TempDir dir("capture_two");
  const Recording rec = simulated(3);
  const auto calib = sim::rigCalibration({});
  double t = 0;
  CaptureStereoCamera cam(twoFiles(dir, rec), calib, fakeClock(&t));
  EXPECT_FALSE(cam.sideBySide());
  EXPECT_EQ(cam.imageSize(), calib.image_size);
  double last = -1;
  for (int i = 0; i < 3; ++i) {
    const StereoFrame f = cam.grab();
    EXPECT_EQ(f.sequence, static_cast<uint64_t>(i + 1));
    ASSERT_EQ(f.left.type(), CV_8UC3);
    EXPECT_LT(meanAbsDiff(f.left, rec.left[i]), 3.0) << i;  // JPEG, not another frame
    EXPECT_LT(meanAbsDiff(f.right, rec.right[i]), 3.0) << i;
    if (i > 0) {
      EXPECT_GT(meanAbsDiff(f.left, rec.left[i - 1]), 6.0) << i;
    }
    EXPECT_GT(f.timestamp_s, last);
    last = f.timestamp_s;
    EXPECT_EQ(f.calibration.P_L, calib.P_L);
  }
  // The end of a file is a fault of the source, named.
  try {
    cam.grab();
    FAIL() << "no error at the end of the file";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDevice);
    EXPECT_NE(std::string(e.what()).find("left.avi"), std::string::npos) << e.what();
  }
}

TEST(CaptureStereoCamera, TheChainFindsTheBooksInCapturedPairs) {
  test::TempDir dir("capture_chain");
  const Recording rec = simulated(2);
  CaptureStereoCamera cam(twoFiles(dir, rec), sim::rigCalibration({}));
  int found = 0, required = 0;
  for (int i = 0; i < 2; ++i) {
    const StereoFrame f = cam.grab();
    const auto res = pipeline::recognizeStereo(f.left, f.right, f.calibration, std::nullopt, {});
    const auto sc = eval::scoreScene(rec.truth[i], res.books);
    found += sc.found;
    required += sc.required;
  }
  EXPECT_GE(required, 3);
  EXPECT_GE(found, required - 1);
}

TEST(CaptureStereoCamera, ASideBySideSourceIsSplitInHalves) {
  test::TempDir dir("capture_sbs");
  cv::Mat l(240, 320, CV_8UC3, cv::Scalar(30, 60, 90)), r(240, 320, CV_8UC3, cv::Scalar(200, 150, 100));
  cv::circle(l, {100, 120}, 40, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::Mat both;
  cv::hconcat(l, r, both);
  const std::string path = dir.file("sbs.avi");
  writeVideo(path, {both, both});
  CaptureOptions o;
  o.left = path;
  CaptureStereoCamera cam(o, std::nullopt);  // recording without a calibration
  EXPECT_TRUE(cam.sideBySide());
  EXPECT_EQ(cam.imageSize(), cv::Size(320, 240));
  const StereoFrame f = cam.grab();
  EXPECT_LT(meanAbsDiff(f.left, l), 3.0);
  EXPECT_LT(meanAbsDiff(f.right, r), 3.0);
  EXPECT_EQ(cv::norm(f.calibration.P_L), 0.0);  // none given
}

TEST(CaptureStereoCamera, BadSourcesAndSizesAreClearErrors) {
  test::TempDir dir("capture_bad");
  auto code = [](const CaptureOptions& o, std::optional<camera::StereoCalibration> c) {
    try {
      CaptureStereoCamera cam(o, std::move(c));
    } catch (const Error& e) {
      return e.code();
    }
    return static_cast<ErrorCode>(-1);
  };
  CaptureOptions o;
  EXPECT_EQ(code(o, std::nullopt), ErrorCode::kBadArgument);  // no source
  o.left = dir.file("missing.avi");
  o.right = dir.file("missing2.avi");
  EXPECT_EQ(code(o, std::nullopt), ErrorCode::kDevice);
  o.fourcc = "MJ";
  EXPECT_EQ(code(o, std::nullopt), ErrorCode::kBadArgument);
  o.fourcc.clear();

  const cv::Mat small(120, 160, CV_8UC3, cv::Scalar(50, 50, 50)), other(100, 160, CV_8UC3, cv::Scalar(50, 50, 50));
  const std::string a = dir.file("a.avi"), b = dir.file("b.avi");
  writeVideo(a, {small});
  writeVideo(b, {other});
  o.left = a;
  o.right = b;
  EXPECT_EQ(code(o, std::nullopt), ErrorCode::kBadImage);  // left and right differ
  o.right = a;
  EXPECT_EQ(code(o, sim::rigCalibration({})), ErrorCode::kBadImage);  // not the calibration's size
  cv::Mat odd(120, 161, CV_8UC3, cv::Scalar(9, 9, 9));
  const std::string c = dir.file("odd.avi");
  writeVideo(c, {odd});
  o.left = c;
  o.right.clear();
  EXPECT_EQ(code(o, std::nullopt), ErrorCode::kBadImage);  // side by side needs an even width
  // An empty file is no video.
  const std::string empty = dir.file("empty.avi");
  { std::ofstream(empty).put('x'); }
  o.left = empty;
  EXPECT_EQ(code(o, std::nullopt), ErrorCode::kDevice);
}

}  // namespace
}  // namespace rovis::drivers
