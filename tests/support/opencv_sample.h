#pragma once
// OpenCV's real stereo chessboard sample in ../shared/data (13 pairs leftNN.jpg / rightNN.jpg,
// 640x480, 9x6 inner corners; there is no pair 10), read as grey chessboard pairs.
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "camera/chessboard_calibration.h"
#include "common/image_pairs.h"

namespace rovis::test {

inline std::filesystem::path openCvStereoSampleDir() {
  return std::filesystem::path(ROVIS_TEST_DATA_DIR) / "opencv-stereo-chessboard";
}

// Empty when the shared data is not beside the checkout (the caller skips).
inline std::vector<camera::ChessboardPair> openCvStereoSample() {
  std::vector<camera::ChessboardPair> pairs;
  const auto dir = openCvStereoSampleDir();
  if (!std::filesystem::exists(dir / "left01.jpg")) return pairs;
  for (const auto& p : listImagePairs(dir.string(), "left", "right").pairs)
    pairs.push_back({p.name, cv::imread(p.left, cv::IMREAD_GRAYSCALE), cv::imread(p.right, cv::IMREAD_GRAYSCALE)});
  return pairs;
}

}  // namespace rovis::test
