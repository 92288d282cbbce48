#pragma once
// The simulated pan-tilt head: each axis moves towards its target at its speed limit (no
// acceleration phase), integrated lazily from the driver clock whenever it is read.
//
// Thread-safe: it stands for a physical device that the pan-tilt driver commands and the
// simulated camera reads (to render the view the head has at the moment of a grab).
#include <mutex>
#include <optional>
#include <string>

#include "drivers/pan_tilt.h"
#include "drivers/stereo_camera.h"

namespace rovis::drivers {

class SimPanTilt : public PanTilt {
 public:
  explicit SimPanTilt(const PanTiltLimits& limits = {}, double pan_deg = 0,
                      double tilt_deg = -50, Clock clock = steadyClock());

  void setTarget(double pan_deg, double tilt_deg) override;
  void stop() override;
  PanTiltState state() const override;
  PanTiltLimits limits() const override;
  void setSpeedLimits(double pan_deg_s, double tilt_deg_s) override;

  // Fault injection for tests and demos: until clearFault(), every call throws
  // rovis::Error(kDevice) with this message.
  void injectFault(const std::string& message);
  void clearFault();

 private:
  void advance() const;  // integrates the motion up to now; mutex held
  void throwIfFaulty() const;

  mutable std::mutex mutex_;
  const PanTiltLimits hardware_;
  PanTiltLimits limits_;
  Clock clock_;
  mutable double pan_, tilt_, last_t_;
  double target_pan_, target_tilt_;
  std::optional<std::string> fault_;
};

}  // namespace rovis::drivers
