#pragma once
// OpenCV FileStorage (YAML/XML) opened with errors a person can act on: a missing file, a file
// that does not parse, a path that cannot be written. `what` names the file's role in messages.
#include <string>

#include <opencv2/core.hpp>

namespace rovis {

cv::FileStorage openForReading(const std::string& path, const std::string& what);  // throws Error
cv::FileStorage openForWriting(const std::string& path, const std::string& what);  // throws Error

}  // namespace rovis
