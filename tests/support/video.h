#pragma once
// Video files as a camera would deliver them, for the live-camera driver's tests: MJPEG in AVI
// through OpenCV's own writer (no FFmpeg or GStreamer needed).
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

namespace rovis::test {

// The frames, in order (all of the first one's size); false when the file cannot be written.
inline bool writeMjpeg(const std::string& path, const std::vector<cv::Mat>& frames) {
  if (frames.empty()) return false;
  cv::VideoWriter w(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                    frames[0].size());
  if (!w.isOpened()) return false;
  for (const auto& f : frames) w.write(f);
  return true;
}

// `frame` repeated `count` times.
inline bool writeMjpeg(const std::string& path, const cv::Mat& frame, int count) {
  return writeMjpeg(path, std::vector<cv::Mat>(static_cast<size_t>(count), frame));
}

}  // namespace rovis::test
