#include "common/file_storage.h"

#include <filesystem>

#include "common/error.h"

namespace rovis {

cv::FileStorage openForReading(const std::string& path, const std::string& what) {
  if (!std::filesystem::is_regular_file(path))
    throw Error(ErrorCode::kFileNotFound, what + " file not found: " + path);
  cv::FileStorage fs;
  bool ok = false;
  try {
    ok = fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw Error(ErrorCode::kCorruptFile, path + ": cannot be parsed as OpenCV YAML/XML");
  return fs;
}

cv::FileStorage openForWriting(const std::string& path, const std::string& what) {
  cv::FileStorage fs;
  bool ok = false;
  try {
    ok = fs.open(path, cv::FileStorage::WRITE);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw Error(ErrorCode::kFileNotFound, "cannot write " + what + " file: " + path);
  return fs;
}

}  // namespace rovis
