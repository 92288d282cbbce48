#pragma once
// A recorded stereo camera: pairs of image files replayed in order (and again from the start),
// with the calibration they were taken with. For recorded sessions of a real rig, and for
// photographs of other desks, behind the same interface as the simulated camera.
//
// Folder layout: DIR/<left_prefix>NAME and DIR/<right_prefix>NAME (png, jpg, bmp, tif) with
// the same NAME are one pair, in the order of NAME, or the other layouts of
// common/image_pairs.h (left/ and right/ folders, names ending with the prefixes); DIR/calib.yml (or `calibration`) holds the
// calibration (camera/stereo_calibration.h). The head does not move: pan/tilt are reported as 0.
#include <string>
#include <vector>

#include "drivers/stereo_camera.h"

namespace rovis::drivers {

struct ReplayOptions {
  std::string left_prefix = "left";
  std::string right_prefix = "right";
  std::string calibration;          // empty: DIR/calib.yml
  double min_frame_interval_s = 0;  // grab() sleeps so that frames are at least this far apart
  bool loop = true;                 // false: grab() throws kDevice after the last pair
};

class ReplayStereoCamera : public StereoCamera {
 public:
  // Throws rovis::Error: kFileNotFound (no folder, no pairs, no calibration), the calibration
  // reader's errors, kBadImage when the first pair cannot be read or does not have the
  // calibration's size.
  explicit ReplayStereoCamera(const std::string& dir, const ReplayOptions& options = {},
                              Clock clock = steadyClock());

  // The next pair. A file that has gone or does not decode, or a pair of another size, throws
  // rovis::Error(kDevice) naming it; the next grab() goes on with the pair after it.
  StereoFrame grab() override;
  cv::Size imageSize() const override { return calib_.image_size; }

  size_t pairCount() const { return left_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  const camera::StereoCalibration& calibration() const { return calib_; }

 private:
  ReplayOptions o_;
  Clock clock_;
  camera::StereoCalibration calib_;
  std::vector<std::string> names_, left_, right_;
  size_t next_ = 0;
  uint64_t sequence_ = 0;
  double last_grab_s_ = -1e300;
};

}  // namespace rovis::drivers
