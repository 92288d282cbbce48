// The simulated pan-tilt head: motion at the speed limit towards the target, limits, faults.
#include <gtest/gtest.h>

#include "common/error.h"
#include "drivers/sim_pan_tilt.h"

namespace rovis::drivers {
namespace {

struct ManualClock {
  double t = 100;
  Clock clock() {
    return [this] { return t; };
  }
};

TEST(SimPanTilt, MovesTowardsTheTargetAtTheSpeedLimit) {
  ManualClock c;
  PanTiltLimits lim;
  lim.max_pan_speed_deg_s = 20;
  lim.max_tilt_speed_deg_s = 10;
  SimPanTilt head(lim, 0, -50, c.clock());
  EXPECT_FALSE(head.state().moving);
  head.setTarget(30, -40);
  c.t += 0.5;
  PanTiltState s = head.state();
  EXPECT_TRUE(s.moving);
  EXPECT_NEAR(s.pan_deg, 10, 1e-9);
  EXPECT_NEAR(s.tilt_deg, -45, 1e-9);
  EXPECT_EQ(s.target_pan_deg, 30);
  c.t += 0.5;  // tilt has arrived (10 deg at 10 deg/s), pan not yet
  s = head.state();
  EXPECT_NEAR(s.tilt_deg, -40, 1e-9);
  EXPECT_NEAR(s.pan_deg, 20, 1e-9);
  c.t += 5;  // never overshoots
  s = head.state();
  EXPECT_DOUBLE_EQ(s.pan_deg, 30);
  EXPECT_DOUBLE_EQ(s.tilt_deg, -40);
  EXPECT_FALSE(s.moving);
  EXPECT_DOUBLE_EQ(s.timestamp_s, c.t);
}

TEST(SimPanTilt, NewTargetAndStopStartFromWhereTheHeadIs) {
  ManualClock c;
  PanTiltLimits lim;
  lim.max_pan_speed_deg_s = 10;
  SimPanTilt head(lim, 0, -50, c.clock());
  head.setTarget(40, -50);
  c.t += 1;
  head.setTarget(-40, -50);  // turns back from 10
  c.t += 1;
  EXPECT_NEAR(head.state().pan_deg, 0, 1e-9);
  head.stop();
  c.t += 1;
  EXPECT_NEAR(head.state().pan_deg, 0, 1e-9);
  EXPECT_FALSE(head.state().moving);
}

TEST(SimPanTilt, SpeedLimitsAreCappedByTheHardware) {
  ManualClock c;
  PanTiltLimits lim;
  lim.max_pan_speed_deg_s = 20;
  SimPanTilt head(lim, 0, -50, c.clock());
  head.setSpeedLimits(5, 5);
  EXPECT_DOUBLE_EQ(head.limits().max_pan_speed_deg_s, 5);
  head.setTarget(10, -50);
  c.t += 1;
  EXPECT_NEAR(head.state().pan_deg, 5, 1e-9);
  head.setSpeedLimits(1000, 1000);
  EXPECT_DOUBLE_EQ(head.limits().max_pan_speed_deg_s, 20);
  EXPECT_THROW(head.setSpeedLimits(0, 5), Error);
}

TEST(SimPanTilt, TargetsOutsideTheLimitsAreRejected) {
  ManualClock c;
  SimPanTilt head({}, 0, -50, c.clock());
  try {
    head.setTarget(500, -50);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadArgument);
    EXPECT_NE(std::string(e.what()).find("pan"), std::string::npos);
  }
  EXPECT_THROW(head.setTarget(0, 60), Error);
  EXPECT_FALSE(head.state().moving);
  PanTiltLimits bad;
  bad.pan_min_deg = 10;
  bad.pan_max_deg = 0;
  EXPECT_THROW(SimPanTilt(bad, 0, 0, c.clock()), Error);
}

TEST(SimPanTilt, DeviceFaultsAreKDeviceAndTheHeadDoesNotMoveMeanwhile) {
  ManualClock c;
  PanTiltLimits lim;
  lim.max_pan_speed_deg_s = 10;
  SimPanTilt head(lim, 0, -50, c.clock());
  head.setTarget(20, -50);
  c.t += 1;
  EXPECT_NEAR(head.state().pan_deg, 10, 1e-9);
  head.injectFault("serial line timeout");
  for (auto call : {0, 1}) {
    try {
      if (call == 0) head.state();
      else head.setTarget(0, -50);
      FAIL() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kDevice);
      EXPECT_NE(std::string(e.what()).find("serial line timeout"), std::string::npos);
    }
  }
  c.t += 5;
  head.clearFault();
  EXPECT_NEAR(head.state().pan_deg, 10, 1e-9);
  c.t += 0.5;
  EXPECT_NEAR(head.state().pan_deg, 15, 1e-9);
}

}  // namespace
}  // namespace rovis::drivers
