#include "drivers/sim_pan_tilt.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"

namespace rovis::drivers {
namespace {

// Moves `pos` towards `target` by at most `max_step`.
double approach(double pos, double target, double max_step) {
  const double d = target - pos;
  if (std::abs(d) <= max_step) return target;
  return pos + (d > 0 ? max_step : -max_step);
}

std::string str(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

SimPanTilt::SimPanTilt(const PanTiltLimits& limits, double pan_deg, double tilt_deg, Clock clock)
    : hardware_(limits), limits_(limits), clock_(std::move(clock)) {
  limits.check();
  if (!clock_) throw Error(ErrorCode::kBadArgument, "SimPanTilt: no clock");
  if (!(pan_deg >= limits.pan_min_deg && pan_deg <= limits.pan_max_deg && tilt_deg >= limits.tilt_min_deg &&
        tilt_deg <= limits.tilt_max_deg))
    throw Error(ErrorCode::kBadArgument, "SimPanTilt: start pose outside the limits");
  pan_ = target_pan_ = pan_deg;
  tilt_ = target_tilt_ = tilt_deg;
  last_t_ = clock_();
}

void SimPanTilt::advance() const {
  const double now = clock_();
  const double dt = std::max(0.0, now - last_t_);
  last_t_ = now;
  pan_ = approach(pan_, target_pan_, limits_.max_pan_speed_deg_s * dt);
  tilt_ = approach(tilt_, target_tilt_, limits_.max_tilt_speed_deg_s * dt);
}

void SimPanTilt::throwIfFaulty() const {
  if (fault_) throw Error(ErrorCode::kDevice, "pan-tilt head: " + *fault_);
}

void SimPanTilt::setTarget(double pan_deg, double tilt_deg) {
  std::lock_guard<std::mutex> lock(mutex_);
  throwIfFaulty();
  if (!(pan_deg >= limits_.pan_min_deg && pan_deg <= limits_.pan_max_deg))
    throw Error(ErrorCode::kBadArgument, "pan-tilt head: pan " + str(pan_deg) +
                                             " deg is outside [" + str(limits_.pan_min_deg) +
                                             ", " + str(limits_.pan_max_deg) + "]");
  if (!(tilt_deg >= limits_.tilt_min_deg && tilt_deg <= limits_.tilt_max_deg))
    throw Error(ErrorCode::kBadArgument, "pan-tilt head: tilt " + str(tilt_deg) +
                                             " deg is outside [" + str(limits_.tilt_min_deg) +
                                             ", " + str(limits_.tilt_max_deg) + "]");
  advance();  // the motion so far happened towards the old target
  target_pan_ = pan_deg;
  target_tilt_ = tilt_deg;
}

void SimPanTilt::stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  throwIfFaulty();
  advance();
  target_pan_ = pan_;
  target_tilt_ = tilt_;
}

PanTiltState SimPanTilt::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  throwIfFaulty();
  advance();
  PanTiltState s;
  s.pan_deg = pan_;
  s.tilt_deg = tilt_;
  s.target_pan_deg = target_pan_;
  s.target_tilt_deg = target_tilt_;
  s.moving = pan_ != target_pan_ || tilt_ != target_tilt_;
  s.timestamp_s = last_t_;
  return s;
}

PanTiltLimits SimPanTilt::limits() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return limits_;
}

void SimPanTilt::setSpeedLimits(double pan_deg_s, double tilt_deg_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  throwIfFaulty();
  if (!(std::isfinite(pan_deg_s) && pan_deg_s > 0 && std::isfinite(tilt_deg_s) && tilt_deg_s > 0))
    throw Error(ErrorCode::kBadArgument, "pan-tilt head: speed limits must be > 0 deg/s");
  advance();
  limits_.max_pan_speed_deg_s = std::min(pan_deg_s, hardware_.max_pan_speed_deg_s);
  limits_.max_tilt_speed_deg_s = std::min(tilt_deg_s, hardware_.max_tilt_speed_deg_s);
}

void SimPanTilt::injectFault(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  fault_ = message;
}

void SimPanTilt::clearFault() {
  std::lock_guard<std::mutex> lock(mutex_);
  last_t_ = clock_();  // a faulty head does not move: no motion for the time it was down
  fault_.reset();
}

}  // namespace rovis::drivers
