#pragma once
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"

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

// Whether the file is JPEG-coded (its first bytes FF D8 FF), whatever its name says.
inline bool isJpegFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[3] = {0, 0, 0};
  in.read(reinterpret_cast<char*>(b), 3);
  return in.gcount() == 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

}  // namespace rovis::cli
