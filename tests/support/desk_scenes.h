#pragma once
// Simulated desk scene `seed` rendered by the default rig, with its marker or without it.
#include <cstdint>

#include "sim/desk_scene.h"

namespace rovis::test {

inline sim::StereoRender renderDesk(int seed, bool marker = true, double lux = 500,
                                    const sim::RigOptions& rig = {}) {
  sim::Scene scene = sim::generateScene(static_cast<uint64_t>(seed));
  scene.desk.draw_marker = marker;
  sim::Illumination light;
  light.lux = lux;
  return sim::renderStereo(scene, rig, light, {}, static_cast<uint64_t>(seed));
}

}  // namespace rovis::test
