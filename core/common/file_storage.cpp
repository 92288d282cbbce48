#include "common/file_storage.h"

#include <filesystem>

#include "common/error.h"

namespace rovis {
namespace {

// cv::FileStorage::open reports some failures by exception and some by its return value.
bool tryOpen(cv::FileStorage* fs, const std::string& path, int mode) {
  try {
    return fs->open(path, mode);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace

cv::FileStorage openForReading(const std::string& path, const std::string& what) {
  if (!std::filesystem::is_regular_file(path))
    throw Error(ErrorCode::kFileNotFound, what + " file not found: " + path);
  cv::FileStorage fs;
  if (!tryOpen(&fs, path, cv::FileStorage::READ))
    throw Error(ErrorCode::kCorruptFile, path + ": cannot be parsed as OpenCV YAML/XML");
  return fs;
}

cv::FileStorage openForWriting(const std::string& path, const std::string& what) {
  cv::FileStorage fs;
  if (!tryOpen(&fs, path, cv::FileStorage::WRITE))
    throw Error(ErrorCode::kFileNotFound, "cannot write " + what + " file: " + path);
  return fs;
}

}  // namespace rovis
