#pragma once
// What the thresholds act on in simulated desk scene `seed` at `lux`: the left image's desk ROI
// (from the marker) with its derivatives and mask, as the chain and the quality surface see it.
#include <optional>

#include "control/quality_surface.h"
#include "desk_scenes.h"
#include "pipeline/recognition_chain.h"

namespace rovis::test {

inline control::SurfaceInput deskSurfaceInput(int seed, double lux, const pipeline::ChainOptions& o = {}) {
  const sim::StereoRender r = renderDesk(seed, true, lux);
  std::optional<roi::MarkerDetection> marker;
  const ImageRoi roi = pipeline::findRoi(segmentation::toGrey(r.left), std::nullopt, o, &marker);
  return control::surfaceInput(r.left, roi, o.boundary);
}

}  // namespace rovis::test
