#pragma once
#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "common/image_file.h"

namespace rovis::cli {

// Reads an image as delivered (colour or grey); throws rovis::Error naming the file.
inline cv::Mat loadImage(const std::string& path, const std::string& what) {
  if (!std::filesystem::is_regular_file(path))
    throw Error(ErrorCode::kFileNotFound, what + " image not found: " + path);
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
  }
  if (img.empty()) throw Error(ErrorCode::kBadImage, what + " image cannot be decoded: " + path);
  return img;
}

}  // namespace rovis::cli
