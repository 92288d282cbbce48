// renderStereo: both camera images and the exact ground truth.
//
// Pipeline per camera: rasterise at `supersampling` x resolution (linear light), INTER_AREA
// down to the image size, resample through the lens distortion (k1 != 0), Gaussian optics
// blur, then the sensor. Textures and lighting are built once and shared by both cameras.
//
// Occlusion: at render resolution, the pixels of a book's top face that win the depth test
// over the pixels inside its projected polygon, both counted inside the (ideal) image; a top
// face entirely outside the image has occluded 0 and in_image 0. With k1 != 0 the counts are
// taken in the ideal image, which covers nearly the same field as the delivered one.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/object_frame.h"
#include "common/quad.h"
#include "sim/internal.h"

namespace rovis::sim {
namespace {

using detail::PinholeCamera;

struct CameraOutput {
  cv::Mat image;
  std::vector<double> occluded, in_image;  // per scene object (books only)
};

CameraOutput renderCamera(const detail::World& world, const Scene& scene, const PinholeCamera& cam,
                          const CameraSettings& cs, float background, uint64_t noise_seed) {
  const int ss = cs.supersampling;
  PinholeCamera ideal = cam;
  std::shared_ptr<const detail::DistortionMap> map;
  int m = 0;
  if (cam.k1 != 0.0) {
    map = detail::distortionMap(cam);
    m = map->margin;
    ideal.K(0, 2) += m;
    ideal.K(1, 2) += m;
    ideal.size = cv::Size(cam.size.width + 2 * m, cam.size.height + 2 * m);
    ideal.k1 = 0;
  }
  const cv::Rect roi(m * ss, m * ss, cam.size.width * ss, cam.size.height * ss);
  detail::Raster r = detail::rasterize(world, ideal, ss, background, roi);

  CameraOutput out;
  const size_t n = scene.objects.size();
  out.occluded.assign(n, 0.0);
  out.in_image.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const int f = world.top_face[i];
    if (f < 0) continue;
    const int inside = r.inside_pixels[f];
    const double area = r.projected_area[f];
    out.in_image[i] = area > 0 ? std::min(1.0, inside / area) : 0.0;
    out.occluded[i] =
        inside > 0 ? std::clamp(1.0 - double(r.visible_pixels[f]) / inside, 0.0, 1.0) : 0.0;
  }

  cv::Mat img = r.image;
  if (map) {
    cv::Mat d;
    cv::remap(img, d, map->map_x, map->map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    img = d;
  }
  if (cs.blur_sigma_px > 0)
    cv::GaussianBlur(img, img, cv::Size(0, 0), cs.blur_sigma_px, cs.blur_sigma_px,
                     cv::BORDER_REFLECT);
  if (!img.isContinuous()) img = img.clone();
  out.image = detail::applySensor(img, cs, noise_seed);
  return out;
}

}  // namespace

StereoRender renderStereo(const Scene& scene, const RigOptions& rig, const Illumination& light,
                          const CameraSettings& camera, uint64_t noise_seed) {
  rig.check();
  light.check();
  camera.check();
  detail::checkScene(scene);
  const auto cams = detail::rigCameras(rig);
  detail::World world = detail::buildWorld(scene);
  detail::bakeLighting(world, scene, light, camera);
  const float bg = detail::backgroundValue(light, camera);

  StereoRender out;
  CameraOutput co[2];
  for (int i = 0; i < 2; ++i)
    co[i] = renderCamera(world, scene, cams[i], camera, bg, detail::mixSeed(noise_seed, i + 1));
  out.left = co[0].image;
  out.right = co[1].image;

  SceneTruth& t = out.truth;
  t.seed = scene.seed;
  t.lux = light.lux;
  t.daylight_fraction = light.daylight_fraction;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const DeskObject& o = scene.objects[i];
    if (o.kind != ObjectKind::kBook) {
      ++t.clutter_count;
      continue;
    }
    const auto world_ccw = detail::topCorners(o);
    Quad q;
    for (int k = 0; k < 4; ++k) q[k] = cams[0].projectDelivered(world_ccw[k]);
    // Make the cycle clockwise on screen, then start at the top-left corner exactly as
    // orderTopLeftClockwise does, carrying the world corners along.
    std::array<cv::Vec3d, 4> wc = world_ccw;
    if (signedArea(q) < 0) {
      std::swap(q[1], q[3]);
      std::swap(wc[1], wc[3]);
    }
    const int s = topLeftShift(q);
    BookTruth b;
    b.id = o.id;
    for (int k = 0; k < 4; ++k) {
      b.corners_world[k] = wc[(k + s) % 4];
      b.corners_left[k] = q[(k + s) % 4];
      b.corners_right[k] = cams[1].projectDelivered(b.corners_world[k]);
    }
    const ObjectFrame frame = objectFrame(b.corners_world);
    b.centre = frame.origin;
    b.yaw_deg = frame.psi_deg;
    b.thickness_m = o.height_m;
    b.occluded_left = co[0].occluded[i];
    b.occluded_right = co[1].occluded[i];
    b.in_image_left = co[0].in_image[i];
    b.in_image_right = co[1].in_image[i];
    b.stacked = o.rests_on >= 0;
    b.title = o.title;
    t.books.push_back(b);
  }
  const DeskLayout& d = scene.desk;
  const double h = 0.5 * d.marker_size_m, z = d.top_z + detail::kMarkerPaperZ;
  const double cx = d.marker_centre.x, cy = d.marker_centre.y;
  t.marker_world = {cv::Vec3d(cx + h, cy + h, z), cv::Vec3d(cx + h, cy - h, z),
                    cv::Vec3d(cx - h, cy - h, z), cv::Vec3d(cx - h, cy + h, z)};
  for (int k = 0; k < 4; ++k) {
    t.marker_left[k] = cams[0].projectDelivered(t.marker_world[k]);
    t.marker_right[k] = cams[1].projectDelivered(t.marker_world[k]);
  }
  return out;
}

}  // namespace rovis::sim
