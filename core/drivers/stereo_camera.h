#pragma once
// Stereo camera driver interface: one grab() delivers a synchronised left/right pair with the
// calibration that holds at the moment of the grab (on a pan-tilt head the projection matrices
// move with the head) and a timestamp. Implementations: SimStereoCamera (sim_stereo_camera.h);
// a file replay or a real camera implement the same interface.
#include <cstdint>
#include <functional>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"

namespace rovis::drivers {

// Seconds on a monotonic clock. Drivers take one so that tests can drive time by hand.
using Clock = std::function<double()>;
Clock steadyClock();

struct StereoFrame {
  // CV_8UC3 BGR, same size. Treat as immutable once delivered: frames are shared (cv::Mat is
  // reference counted) between the camera, the processing chain and the views.
  cv::Mat left, right;
  camera::StereoCalibration calibration;  // world (robot base) -> pixels, at the grab's head pose
  double timestamp_s = 0;                 // clock of the driver, when the exposure was taken
  uint64_t sequence = 0;                  // 1, 2, ... per driver
  double pan_deg = 0, tilt_deg = 0;       // head pose the pair was taken at
};

class StereoCamera {
 public:
  virtual ~StereoCamera() = default;
  // Blocks until a pair is available. Throws rovis::Error(kDevice) on a device fault.
  virtual StereoFrame grab() = 0;
  virtual cv::Size imageSize() const = 0;
};

}  // namespace rovis::drivers
