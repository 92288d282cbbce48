#include "common/error.h"

namespace rovis {

const char* errorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kFileNotFound: return "file not found";
    case ErrorCode::kCorruptFile: return "corrupt file";
    case ErrorCode::kBadCalibration: return "bad calibration";
    case ErrorCode::kBadImage: return "bad image";
    case ErrorCode::kBadArgument: return "bad argument";
    case ErrorCode::kNotFound: return "not found";
    case ErrorCode::kDevice: return "device error";
  }
  return "error";
}

}  // namespace rovis
