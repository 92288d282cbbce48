#include "drivers/sim_stereo_camera.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "common/error.h"

namespace rovis::drivers {
namespace {

constexpr int kNoiseMargin = 64;  // the noise field is this much larger than the image per side

void require(bool ok, const std::string& message) {
  if (!ok) throw Error(ErrorCode::kBadArgument, message);
}

}  // namespace

void SimCameraOptions::check() const {
  rig.check();
  scene.check();
  light.check();
  camera.check();
  require(std::isfinite(extra_noise_sigma) && extra_noise_sigma >= 0 && extra_noise_sigma <= 20,
          "SimCameraOptions: extra_noise_sigma must be in [0, 20] DN");
  require(std::isfinite(min_frame_interval_s) && min_frame_interval_s >= 0 &&
              min_frame_interval_s <= 10,
          "SimCameraOptions: min_frame_interval_s must be in [0, 10] s");
}

SimStereoCamera::SimStereoCamera(const SimCameraOptions& options,
                                 std::shared_ptr<const PanTilt> head, Clock clock)
    : o_(options), head_(std::move(head)), clock_(std::move(clock)) {
  o_.check();
  require(static_cast<bool>(clock_), "SimStereoCamera: no clock");
  scene_ = sim::generateScene(o_.scene_seed, o_.scene);
  if (o_.extra_noise_sigma > 0) {
    // One Gaussian field, split into its positive and negative parts so that adding it to an
    // 8-bit image is two saturating SIMD operations.
    const cv::Size s(o_.rig.image_size.width + 2 * kNoiseMargin,
                     o_.rig.image_size.height + 2 * kNoiseMargin);
    cv::Mat n(s, CV_32FC3);
    cv::RNG rng(0x5EED);
    rng.fill(n, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(o_.extra_noise_sigma));
    cv::Mat pos = cv::max(n, 0.0), neg = cv::max(-n, 0.0);
    pos.convertTo(noise_pos_, CV_8UC3);  // rounds to nearest
    neg.convertTo(noise_neg_, CV_8UC3);
  }
}

void SimStereoCamera::setLux(double lux) {
  require(std::isfinite(lux) && lux >= 1 && lux <= 100000,
          "SimStereoCamera: lux must be in [1, 100000]");
  o_.light.lux = lux;
}

void SimStereoCamera::setDaylightFraction(double f) {
  require(std::isfinite(f) && f >= 0 && f <= 1,
          "SimStereoCamera: daylight fraction must be in [0, 1]");
  o_.light.daylight_fraction = f;
}

void SimStereoCamera::setSceneSeed(uint64_t seed) {
  o_.scene_seed = seed;
  scene_ = sim::generateScene(seed, o_.scene);
  cached_key_.reset();
}

void SimStereoCamera::injectFault(const std::string& message) { fault_ = message; }
void SimStereoCamera::clearFault() { fault_.reset(); }

void SimStereoCamera::addNoise(const cv::Mat& clean, cv::Mat* out) {
  if (noise_pos_.empty()) {
    *out = clean.clone();
    return;
  }
  std::uniform_int_distribution<int> off(0, 2 * kNoiseMargin);
  const cv::Rect r(off(rng_), off(rng_), clean.cols, clean.rows);
  cv::add(clean, noise_pos_(r), *out);
  cv::subtract(*out, noise_neg_(r), *out);
}

StereoFrame SimStereoCamera::grab() {
  if (fault_) throw Error(ErrorCode::kDevice, "stereo camera: " + *fault_);
  if (o_.min_frame_interval_s > 0) {
    const double wait = last_grab_t_ + o_.min_frame_interval_s - clock_();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }
  sim::RigOptions rig = o_.rig;
  if (head_) {
    const PanTiltState s = head_->state();  // throws kDevice when the head is down
    rig.pan_deg = s.pan_deg;
    rig.tilt_deg = s.tilt_deg;
  }
  const double t = clock_();
  last_grab_t_ = t;
  StereoFrame f;
  f.timestamp_s = t;
  f.sequence = ++sequence_;
  f.pan_deg = rig.pan_deg;
  f.tilt_deg = rig.tilt_deg;
  f.calibration = sim::rigCalibration(rig);

  const CacheKey key{o_.scene_seed, o_.light.lux, o_.light.daylight_fraction, rig.pan_deg,
                     rig.tilt_deg};
  if (o_.cache_renders && cached_key_ && *cached_key_ == key) {
    addNoise(cached_.left, &f.left);
    addNoise(cached_.right, &f.right);
    truth_ = cached_.truth;
    return f;
  }
  // Every uncached render draws its own sensor noise; a cached one adds fresh noise per frame.
  sim::StereoRender r = sim::renderStereo(scene_, rig, o_.light, o_.camera, sequence_);
  ++renders_;
  truth_ = r.truth;
  if (o_.cache_renders) {
    cached_ = r;
    cached_key_ = key;
    addNoise(r.left, &f.left);
    addNoise(r.right, &f.right);
  } else {
    f.left = r.left;
    f.right = r.right;
  }
  return f;
}

}  // namespace rovis::drivers
