// The recorded stereo camera: pairs replayed in name order and looped, with their calibration,
// and every bad folder, file and size a clear error (a bad pair during the replay is a device
// fault for that grab only).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/stereo_calibration.h"
#include "common/error.h"
#include "drivers/replay_stereo_camera.h"
#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"
#include "../../support/temp_dir.h"

namespace rovis::drivers {
namespace {

namespace fs = std::filesystem;

class Replay : public ::testing::Test {
 protected:
  void SetUp() override {
    const sim::RigOptions rig;
    for (int s : {2, 1}) {  // written out of order: replayed by name
      const sim::StereoRender r = sim::renderStereo(sim::generateScene(static_cast<uint64_t>(s)), rig, {}, {},
                                                    static_cast<uint64_t>(s));
      cv::imwrite(path("left_0" + std::to_string(s) + ".png"), r.left);
      cv::Mat grey;
      cv::cvtColor(r.right, grey, cv::COLOR_BGR2GRAY);  // a grey camera: delivered as BGR
      cv::imwrite(path("right_0" + std::to_string(s) + ".png"), grey);
      left_[s] = r.left;
    }
    camera::saveCalibration(sim::rigCalibration(rig), path("calib.yml"));
  }
  std::string path(const std::string& f) const { return temp_.file(f); }
  const rovis::test::TempDir temp_{"replay"};
  const fs::path dir_ = temp_.path();
  std::map<int, cv::Mat> left_;
};

TEST_F(Replay, PairsInNameOrderLoopedWithTheirCalibration) {
  double t = 5;
  ReplayStereoCamera cam(dir_.string(), {}, [&t] { return t; });
  ASSERT_EQ(cam.pairCount(), 2u);
  EXPECT_EQ(cam.names()[0], "_01.png");
  EXPECT_EQ(cam.imageSize(), cv::Size(1024, 768));
  const StereoFrame a = cam.grab();
  EXPECT_EQ(a.sequence, 1u);
  EXPECT_DOUBLE_EQ(a.timestamp_s, 5);
  EXPECT_EQ(a.left.type(), CV_8UC3);
  EXPECT_EQ(a.right.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(a.left, left_[1], cv::NORM_INF), 0);
  EXPECT_LT(cv::norm(a.calibration.P_L - sim::rigCalibration({}).P_L), 1e-9);
  const StereoFrame b = cam.grab();
  EXPECT_EQ(cv::norm(b.left, left_[2], cv::NORM_INF), 0);
  const StereoFrame c = cam.grab();  // again from the start
  EXPECT_EQ(c.sequence, 3u);
  EXPECT_EQ(cv::norm(c.left, left_[1], cv::NORM_INF), 0);
  // The chain runs on it (grey right camera included).
  const auto res = pipeline::recognizeStereo(c.left, c.right, c.calibration, std::nullopt, {});
  EXPECT_GE(res.books.size(), 2u);

  ReplayOptions once;
  once.loop = false;
  ReplayStereoCamera single(dir_.string(), once);
  single.grab();
  single.grab();
  EXPECT_THROW(single.grab(), Error);
}

TEST_F(Replay, BadFoldersFilesAndSizes) {
  auto code = [](const auto& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kDevice;  // "no error" is not expected below
  };
  EXPECT_EQ(code([&] { ReplayStereoCamera c((dir_ / "none").string()); }), ErrorCode::kFileNotFound);
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(code([&] { ReplayStereoCamera c((dir_ / "empty").string()); }), ErrorCode::kFileNotFound);
  ReplayOptions other;
  other.calibration = path("missing.yml");
  EXPECT_EQ(code([&] { ReplayStereoCamera c(dir_.string(), other); }), ErrorCode::kFileNotFound);
  ReplayOptions same;
  same.right_prefix = "left";
  EXPECT_EQ(code([&] { ReplayStereoCamera c(dir_.string(), same); }), ErrorCode::kBadArgument);
  // A calibration for another size.
  camera::StereoCalibration small = sim::rigCalibration({});
  small.image_size = {640, 480};
  camera::saveCalibration(small, path("small.yml"));
  ReplayOptions wrong;
  wrong.calibration = path("small.yml");
  EXPECT_EQ(code([&] { ReplayStereoCamera c(dir_.string(), wrong); }), ErrorCode::kBadImage);

  // During the replay: a pair that no longer decodes is a fault of that grab only.
  ReplayStereoCamera cam(dir_.string());
  std::ofstream(path("right_02.png"), std::ios::trunc) << "not a png any more";
  cam.grab();
  EXPECT_EQ(code([&] { cam.grab(); }), ErrorCode::kDevice);
  EXPECT_NO_THROW(cam.grab());  // the next one (pair 1 again)
}

}  // namespace
}  // namespace rovis::drivers
