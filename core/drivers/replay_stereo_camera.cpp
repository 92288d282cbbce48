#include "drivers/replay_stereo_camera.h"

#include <chrono>
#include <filesystem>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/image_pairs.h"

namespace rovis::drivers {

namespace {

// BGR as StereoFrame wants it; empty when the file is gone or does not decode.
cv::Mat readBgr(const std::string& path) {
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    m.release();
  }
  return m;
}

}  // namespace

ReplayStereoCamera::ReplayStereoCamera(const std::string& dir, const ReplayOptions& o, Clock clock)
    : o_(o), clock_(std::move(clock)) {
  if (!(o.min_frame_interval_s >= 0 && o.min_frame_interval_s <= 60))
    throw Error(ErrorCode::kBadArgument, "replay frame interval must be in [0, 60] s");
  const ImagePairListing listing = listImagePairs(dir, o.left_prefix, o.right_prefix);
  if (listing.pairs.empty())
    throw Error(ErrorCode::kFileNotFound, "no stereo pairs " + o.left_prefix + "NAME / " + o.right_prefix +
                                              "NAME (or in " + o.left_prefix + "/ and " + o.right_prefix +
                                              "/ folders) in " + dir);
  for (const auto& p : listing.pairs) {
    names_.push_back(p.name);
    left_.push_back(p.left);
    right_.push_back(p.right);
  }
  const std::string calib = o.calibration.empty() ? (std::filesystem::path(dir) / "calib.yml").string() : o.calibration;
  calib_ = camera::loadCalibration(calib);
  const cv::Mat l = readBgr(left_[0]), r = readBgr(right_[0]);
  if (l.empty() || r.empty())
    throw Error(ErrorCode::kBadImage, "first pair cannot be read: " + (l.empty() ? left_[0] : right_[0]));
  if (l.size() != calib_.image_size || r.size() != calib_.image_size)
    throw Error(ErrorCode::kBadImage, "first pair is " + std::to_string(l.cols) + "x" + std::to_string(l.rows) +
                                          " but the calibration is for " + std::to_string(calib_.image_size.width) +
                                          "x" + std::to_string(calib_.image_size.height));
}

StereoFrame ReplayStereoCamera::grab() {
  if (next_ >= left_.size()) {
    if (!o_.loop) throw Error(ErrorCode::kDevice, "replay: no more pairs");
    next_ = 0;
  }
  if (o_.min_frame_interval_s > 0) {
    const double wait = last_grab_s_ + o_.min_frame_interval_s - clock_();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }
  const size_t i = next_++;
  last_grab_s_ = clock_();
  StereoFrame f;
  f.left = readBgr(left_[i]);
  f.right = readBgr(right_[i]);
  if (f.left.empty() || f.right.empty())
    throw Error(ErrorCode::kDevice, "replay: cannot read " + (f.left.empty() ? left_[i] : right_[i]));
  if (f.left.size() != calib_.image_size || f.right.size() != calib_.image_size)
    throw Error(ErrorCode::kDevice, "replay: pair " + names_[i] + " is not " +
                                        std::to_string(calib_.image_size.width) + "x" +
                                        std::to_string(calib_.image_size.height));
  f.calibration = calib_;
  f.timestamp_s = last_grab_s_;
  f.sequence = ++sequence_;
  return f;
}

}  // namespace rovis::drivers
