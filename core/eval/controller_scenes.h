#pragma once
// The simulated desks of the controller's acceptance test (tests/core/control/controller_test.cpp)
// and of the study behind its options (bench/controller_study.cpp): one definition, so that the
// study measures exactly the scenes the test judges.
#include <cstdint>

#include "control/quality_surface.h"

namespace rovis::eval {

// Illuminance of scene `seed` in the acceptance set: spread log-uniformly over 15-1200 lx.
double controllerSceneLux(uint64_t seed);

// The surface input (desk ROI from the marker, default chain options) of the left image of scene
// `seed` at `lux`, with a share of daylight of (seed % 3) * 0.4.
control::SurfaceInput controllerSceneInput(uint64_t seed, double lux);

}  // namespace rovis::eval
