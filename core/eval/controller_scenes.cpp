#include "eval/controller_scenes.h"

#include <cmath>
#include <optional>

#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"

namespace rovis::eval {

double controllerSceneLux(uint64_t seed) { return 15.0 * std::pow(80.0, ((seed * 37) % 50) / 49.0); }

control::SurfaceInput controllerSceneInput(uint64_t seed, double lux) {
  sim::Illumination light;
  light.lux = lux;
  light.daylight_fraction = (seed % 3) * 0.4;
  const auto r = sim::renderStereo(sim::generateScene(seed), sim::RigOptions{}, light, {}, seed);
  const pipeline::ChainOptions o;
  std::optional<roi::MarkerDetection> marker;
  const ImageRoi roi = pipeline::findRoi(segmentation::toGrey(r.left), std::nullopt, o, &marker);
  return control::surfaceInput(r.left, roi, o.boundary);
}

}  // namespace rovis::eval
