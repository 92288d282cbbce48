#pragma once
// Domain errors: bad input from a user, a file or a device. Invariants use assert instead.
#include <stdexcept>
#include <string>

namespace rovis {

enum class ErrorCode {
  kFileNotFound,     // a path that does not exist or cannot be opened
  kCorruptFile,      // a file that exists but cannot be parsed
  kBadCalibration,   // singular, non-finite or inconsistent camera data
  kBadImage,         // unreadable, empty or wrongly sized image
  kBadArgument,      // an option value outside its documented range
  kNotFound,         // something the chain needs is not in view (e.g. the desk marker)
  kDevice,           // a driver fault or timeout
};

const char* errorCodeName(ErrorCode code);

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace rovis
