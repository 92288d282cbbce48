#pragma once
// A live stereo camera through OpenCV's video I/O (V4L2 devices, GStreamer or FFmpeg sources,
// video files): either two sources, one per lens, or one source whose frames hold the left and
// the right image side by side (many USB stereo cameras deliver that). Behind the same interface
// as the simulated and the replayed rig.
//
// Two sources are synchronised as OpenCV recommends for several cameras: both are grabbed first
// (VideoCapture::grab, which only latches a frame), then decoded (retrieve), so that the pair's
// exposures are as close as the devices allow; the timestamp is taken between the grabs. The
// head does not move the camera here: pan/tilt are reported as 0 and the calibration is the one
// given.
#include <memory>
#include <optional>
#include <string>

#include "drivers/stereo_camera.h"

namespace cv {
class VideoCapture;
}

namespace rovis::drivers {

struct CaptureOptions {
  // A source is a device index ("0"), a device path ("/dev/video2"), a video file or a URL /
  // GStreamer pipeline, as cv::VideoCapture opens it.
  std::string left;
  std::string right;          // empty: `left` delivers both images side by side (left half first)
  // Size to ask the device for, per lens (a side-by-side source is asked for twice the width);
  // 0 = the calibration's size, or the device's default without one. Files and streams ignore
  // it.
  cv::Size request_size{0, 0};
  std::string fourcc;         // e.g. "MJPG" (USB bandwidth); empty = the device's default
  // A source that stops delivering (a camera unplugged, a stream that broke) is reopened once
  // per grab() before the fault is reported; a file at its end is not.
  bool reopen = true;

  void check() const;  // throws rovis::Error(kBadArgument)
};

class CaptureStereoCamera : public StereoCamera {
 public:
  // Opens the sources and reads a first pair. Throws rovis::Error: kBadArgument (options),
  // kDevice (a source does not open or delivers no frame), kBadImage (the two images differ in
  // size, an odd side-by-side width, or the calibration is for another size).
  // Without a calibration (recording chessboard pairs to calibrate the rig from) frames carry a
  // default one, which the chain refuses.
  CaptureStereoCamera(const CaptureOptions& options,
                      std::optional<camera::StereoCalibration> calibration,
                      Clock clock = steadyClock());
  ~CaptureStereoCamera() override;

  // The next pair. Throws rovis::Error(kDevice) naming the source when it delivers nothing
  // (after one reopen), or a pair of another size than the first.
  StereoFrame grab() override;
  cv::Size imageSize() const override { return size_; }
  bool sideBySide() const { return o_.right.empty(); }

 private:
  std::unique_ptr<cv::VideoCapture> open(const std::string& source, cv::Size request) const;
  StereoFrame read();

  CaptureOptions o_;
  std::optional<camera::StereoCalibration> calib_;
  Clock clock_;
  std::unique_ptr<cv::VideoCapture> left_, right_;
  cv::Size size_;
  cv::Size request_;  // asked of each source (0 x 0: its default)
  uint64_t sequence_ = 0;
  std::optional<StereoFrame> first_;  // read by the constructor, delivered by the first grab()
};

}  // namespace rovis::drivers
