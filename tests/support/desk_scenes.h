#pragma once
// Simulated desk scene `seed` rendered by the default rig, with its marker or without it.
#include <cstdint>

#include "camera/stereo_calibration.h"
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

// `calib` with one camera above the other: the right camera is the left one moved by the
// baseline across the baseline and the optical axis, so rectified epipolar lines are columns.
inline camera::StereoCalibration verticalRig(const camera::StereoCalibration& calib) {
  camera::StereoCalibration vertical = calib;
  const cv::Matx33d M = calib.P_L.get_minor<3, 3>(0, 0);
  const cv::Vec3d C = camera::StereoCalibration::cameraCentre(calib.P_L);
  const cv::Vec3d baseline = camera::StereoCalibration::cameraCentre(calib.P_R) - C;
  cv::Vec3d across = baseline.cross(cv::Vec3d(M(2, 0), M(2, 1), M(2, 2)));
  across *= cv::norm(baseline) / cv::norm(across);
  const cv::Vec3d t = -(M * (C + across));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) vertical.P_R(r, c) = M(r, c);
    vertical.P_R(r, 3) = t[r];
  }
  return vertical;
}

}  // namespace rovis::test
