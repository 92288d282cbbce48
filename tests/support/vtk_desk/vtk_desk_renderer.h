#pragma once
// A second, independent renderer of the simulated desk: the scene generator's geometry (book
// boxes, sheets, pens, mugs, the marker) drawn by VTK's OpenGL pipeline with textures, lights,
// shadow maps and a sensor model of this file's own, none of them shared with core/sim's
// rasteriser. It exists to check that the chain is not fitted to one renderer: covers, desk,
// page edges, shading, anti-aliasing, shadows, noise and colour filtering all differ from
// core/sim. Ground truth (corners, occlusion) is the simulator's, which depends on the geometry
// only.
//
// Needs an X display with OpenGL (Xvfb + Mesa llvmpipe is enough; tests/ui/run_under_x.sh).
#include <cstdint>
#include <memory>

#include <opencv2/core.hpp>

#include "sim/desk_scene.h"

namespace rovis::testing {

struct VtkRenderOptions {
  double lux = 500.0;              // desk illuminance; the exposure is fixed at reference_lux
  double reference_lux = 500.0;
  double daylight_fraction = 0.0;  // share of the light from a window at +Y (with a gradient)
  bool shadows = true;             // VTK's shadow maps for both lights
  bool bayer = true;               // sample through an RGGB mosaic and demosaic (a colour camera)
  double full_well_e = 9000.0;     // shot noise; read noise in electrons
  double read_noise_e = 4.0;
  double blur_sigma_px = 0.45;     // optics, after VTK's multisampling
  int jpeg_quality = 0;            // > 0: both images through JPEG at this quality
  void check() const;              // throws rovis::Error(kBadArgument)
};

struct VtkStereoRender {
  cv::Mat left, right;  // CV_8UC3, BGR
  sim::SceneTruth truth;
};

class VtkDeskRenderer {
 public:
  VtkDeskRenderer();
  ~VtkDeskRenderer();
  VtkDeskRenderer(const VtkDeskRenderer&) = delete;
  VtkDeskRenderer& operator=(const VtkDeskRenderer&) = delete;

  // Both camera images of the scene seen by the rig (pinhole: the rig's k1 is ignored and must
  // be 0), with the simulator's ground truth for the same geometry and light.
  VtkStereoRender render(const sim::Scene& scene, const sim::RigOptions& rig,
                         const VtkRenderOptions& options, uint64_t noise_seed = 1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rovis::testing
