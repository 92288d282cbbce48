#pragma once
// Pan-tilt head driver interface (a two-axis robot with position control, speed limits and a
// state, as ViSP models its heads). Angles in degrees: pan about world Z (positive turns the view
// to the left), tilt about the head's Y axis (negative looks down), as sim::RigOptions.
namespace rovis::drivers {

struct PanTiltLimits {
  double pan_min_deg = -120, pan_max_deg = 120;
  double tilt_min_deg = -85, tilt_max_deg = 10;
  double max_pan_speed_deg_s = 60;   // the head never turns faster than this
  double max_tilt_speed_deg_s = 45;
  void check() const;  // throws rovis::Error(kBadArgument)
};

struct PanTiltState {
  double pan_deg = 0, tilt_deg = 0;                 // where the head is
  double target_pan_deg = 0, target_tilt_deg = 0;   // where it is going
  bool moving = false;
  double timestamp_s = 0;                           // driver clock of this reading
};

class PanTilt {
 public:
  virtual ~PanTilt() = default;
  // Starts a move towards (pan, tilt). Throws rovis::Error(kBadArgument) outside the limits and
  // rovis::Error(kDevice) on a device fault.
  virtual void setTarget(double pan_deg, double tilt_deg) = 0;
  virtual void stop() = 0;  // target := current position
  virtual PanTiltState state() const = 0;  // throws rovis::Error(kDevice) on a fault
  virtual PanTiltLimits limits() const = 0;
  // Lowers (or raises, up to the hardware limits) the speeds; throws kBadArgument if not > 0.
  virtual void setSpeedLimits(double pan_deg_s, double tilt_deg_s) = 0;
};

}  // namespace rovis::drivers
