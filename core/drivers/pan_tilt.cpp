#include "drivers/pan_tilt.h"

#include <chrono>
#include <cmath>
#include <string>

#include "common/error.h"
#include "drivers/stereo_camera.h"

namespace rovis::drivers {

Clock steadyClock() {
  return [] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
}

void PanTiltLimits::check() const {
  auto ok = [](double v) { return std::isfinite(v); };
  if (!(ok(pan_min_deg) && ok(pan_max_deg) && pan_min_deg < pan_max_deg && pan_min_deg >= -180 &&
        pan_max_deg <= 180))
    throw Error(ErrorCode::kBadArgument,
                "PanTiltLimits: need -180 <= pan_min_deg < pan_max_deg <= 180");
  if (!(ok(tilt_min_deg) && ok(tilt_max_deg) && tilt_min_deg < tilt_max_deg &&
        tilt_min_deg >= -90 && tilt_max_deg <= 90))
    throw Error(ErrorCode::kBadArgument,
                "PanTiltLimits: need -90 <= tilt_min_deg < tilt_max_deg <= 90");
  if (!(ok(max_pan_speed_deg_s) && max_pan_speed_deg_s > 0 && ok(max_tilt_speed_deg_s) &&
        max_tilt_speed_deg_s > 0))
    throw Error(ErrorCode::kBadArgument, "PanTiltLimits: speed limits must be > 0 deg/s");
}

}  // namespace rovis::drivers
