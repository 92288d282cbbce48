#pragma once
// The simulated stereo camera: sim::renderStereo of a generated desk scene, seen from the rig at
// the pan-tilt head's current pose, under the current illumination.
//
// Rendering one pair costs 150-190 ms on one core, more than the chain. A static scene seen from
// a still head under constant light gives the same picture up to sensor noise, so the clean
// render is kept per (scene seed, lux, daylight, pan, tilt) and each grab adds fresh noise to it
// (a zero-mean Gaussian field of extra_noise_sigma DN, drawn once and read at a random offset per
// frame: a few milliseconds per pair). A moving head renders every frame.
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "drivers/pan_tilt.h"
#include "drivers/stereo_camera.h"
#include "sim/desk_scene.h"

namespace rovis::drivers {

struct SimCameraOptions {
  sim::RigOptions rig;             // pan_deg/tilt_deg are taken from the head, when there is one
  sim::SceneOptions scene;
  uint64_t scene_seed = 1;
  sim::Illumination light;
  sim::CameraSettings camera;
  double extra_noise_sigma = 1.0;  // DN, fresh per frame on top of the cached render; [0, 20]
  bool cache_renders = true;       // false: render every grab (then noise differs per render)
  double min_frame_interval_s = 0; // grab() sleeps so that frames are at least this far apart
  void check() const;              // throws rovis::Error(kBadArgument)
};

class SimStereoCamera : public StereoCamera {
 public:
  // head may be null: then the rig's own pan/tilt are used.
  explicit SimStereoCamera(const SimCameraOptions& options = {},
                           std::shared_ptr<const PanTilt> head = nullptr,
                           Clock clock = steadyClock());

  StereoFrame grab() override;
  cv::Size imageSize() const override { return o_.rig.image_size; }

  void setLux(double lux);                 // throws rovis::Error(kBadArgument) unless in [1, 100000]
  void setDaylightFraction(double f);      // [0, 1]
  void setSceneSeed(uint64_t seed);        // a new scene
  double lux() const { return o_.light.lux; }
  uint64_t sceneSeed() const { return o_.scene_seed; }
  const sim::Scene& scene() const { return scene_; }
  // Ground truth of the last grab (for tests and the evaluation; a real camera has none).
  const sim::SceneTruth& lastTruth() const { return truth_; }
  int renders() const { return renders_; }  // full renders so far (cache misses)

  void injectFault(const std::string& message);  // grab() throws rovis::Error(kDevice) until
  void clearFault();                             // clearFault()

 private:
  void addNoise(const cv::Mat& clean, cv::Mat* out);

  SimCameraOptions o_;
  std::shared_ptr<const PanTilt> head_;
  Clock clock_;
  sim::Scene scene_;
  struct CacheKey {
    uint64_t seed = 0;
    double lux = 0, daylight = 0, pan = 0, tilt = 0;
    bool operator==(const CacheKey& k) const {
      return seed == k.seed && lux == k.lux && daylight == k.daylight && pan == k.pan &&
             tilt == k.tilt;
    }
  };
  std::optional<CacheKey> cached_key_;
  sim::StereoRender cached_;
  sim::SceneTruth truth_;
  cv::Mat noise_pos_, noise_neg_;  // |noise| split by sign, CV_8UC3, larger than the image
  std::mt19937_64 rng_{12345};
  uint64_t sequence_ = 0;
  int renders_ = 0;
  double last_grab_t_ = -1e300;
  std::optional<std::string> fault_;
};

}  // namespace rovis::drivers
