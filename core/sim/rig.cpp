// The simulated pan-tilt stereo rig, option checks and the desk geometry in the marker frame.
#include <cmath>
#include <sstream>

#include "sim/desk_scene.h"
#include "sim/internal.h"

namespace rovis::sim {
namespace {

using detail::require;

bool finite(double v) { return std::isfinite(v); }

std::string str(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

cv::Matx33d rotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

cv::Matx33d rotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}

}  // namespace

void RigOptions::check() const {
  require(image_size.width > 0 && image_size.height > 0 && image_size.width <= 8192 &&
              image_size.height <= 8192,
          "RigOptions: image_size must be positive and at most 8192x8192, got " +
              std::to_string(image_size.width) + "x" + std::to_string(image_size.height));
  require(finite(focal_px) && focal_px > 0,
          "RigOptions: focal_px must be > 0 (pixels), got " + str(focal_px));
  require(finite(baseline_m) && baseline_m > 0 && baseline_m <= 2.0,
          "RigOptions: baseline_m must be in (0, 2] metres, got " + str(baseline_m));
  require(finite(head_position[0]) && finite(head_position[1]) && finite(head_position[2]),
          "RigOptions: head_position must be finite");
  require(finite(pan_deg) && std::abs(pan_deg) <= 180.0,
          "RigOptions: pan_deg must be in [-180, 180], got " + str(pan_deg));
  require(finite(tilt_deg) && std::abs(tilt_deg) <= 90.0,
          "RigOptions: tilt_deg must be in [-90, 90], got " + str(tilt_deg));
  require(finite(k1) && std::abs(k1) <= 0.5,
          "RigOptions: k1 must be in [-0.5, 0.5], got " + str(k1));
}

RigOptions RigOptions::withImageSize(cv::Size size) const {
  RigOptions r = *this;
  r.image_size = size;
  if (image_size.width > 0) r.focal_px = focal_px * size.width / image_size.width;
  r.check();
  return r;
}

void DeskLayout::check() const {
  require(finite(x_near) && finite(x_far) && x_far - x_near >= 0.3,
          "DeskLayout: x_far must exceed x_near by at least 0.3 m");
  require(finite(y_right) && finite(y_left) && y_left - y_right >= 0.3,
          "DeskLayout: y_left must exceed y_right by at least 0.3 m");
  require(finite(top_z), "DeskLayout: top_z must be finite");
  require(finite(marker_size_m) && marker_size_m > 0.01 && marker_size_m <= 0.3,
          "DeskLayout: marker_size_m must be in (0.01, 0.3], got " + str(marker_size_m));
  require(
      marker_id >= 0 && marker_id < 50,
      "DeskLayout: marker_id must be in [0, 49] (DICT_4X4_50), got " + std::to_string(marker_id));
  const double h = 0.5 * detail::kMarkerPaperScale * marker_size_m;
  require(finite(marker_centre.x) && finite(marker_centre.y) && marker_centre.x - h >= x_near &&
              marker_centre.x + h <= x_far && marker_centre.y - h >= y_right &&
              marker_centre.y + h <= y_left,
          "DeskLayout: the marker paper (1.25 x marker_size_m) must lie on the desk");
}

void SceneOptions::check() const {
  require(min_books >= 0 && max_books >= min_books && max_books <= 20,
          "SceneOptions: need 0 <= min_books <= max_books <= 20, got " + std::to_string(min_books) +
              ".." + std::to_string(max_books));
  require(finite(stack_probability) && stack_probability >= 0 && stack_probability <= 1,
          "SceneOptions: stack_probability must be in [0, 1]");
  require(max_sheets >= 0 && max_sheets <= 10, "SceneOptions: max_sheets must be in [0, 10]");
  require(max_pens >= 0 && max_pens <= 10, "SceneOptions: max_pens must be in [0, 10]");
  require(finite(mug_probability) && mug_probability >= 0 && mug_probability <= 1,
          "SceneOptions: mug_probability must be in [0, 1]");
  require(catalog.empty() || static_cast<int>(catalog.size()) >= min_books,
          "SceneOptions: the catalog has " + std::to_string(catalog.size()) +
              " books, fewer than min_books = " + std::to_string(min_books));
  for (size_t i = 0; i < catalog.size(); ++i) {
    const BookSpec& b = catalog[i];
    require(finite(b.length_m) && finite(b.width_m) && finite(b.height_m) && b.width_m > 0 &&
                b.width_m <= b.length_m && b.length_m <= 1.0 && b.height_m > 0 && b.height_m <= 0.2,
            "SceneOptions: catalog book " + std::to_string(i) +
                " needs 0 < width_m <= length_m <= 1 and 0 < height_m <= 0.2");
  }
  desk.check();
}

void Illumination::check() const {
  require(finite(lux) && lux >= 1.0 && lux <= 100000.0,
          "Illumination: lux must be in [1, 100000], got " + str(lux));
  require(finite(daylight_fraction) && daylight_fraction >= 0 && daylight_fraction <= 1,
          "Illumination: daylight_fraction must be in [0, 1], got " + str(daylight_fraction));
  // The daylight factor across the desk is 1 +- window_gradient / 2; it must stay positive.
  require(finite(window_gradient) && window_gradient >= 0 && window_gradient <= 1.9,
          "Illumination: window_gradient must be in [0, 1.9], got " + str(window_gradient));
}

void CameraSettings::check() const {
  require(finite(reference_lux) && reference_lux > 0,
          "CameraSettings: reference_lux must be > 0, got " + str(reference_lux));
  require(finite(white_level) && white_level > 0 && white_level <= 2.0,
          "CameraSettings: white_level must be in (0, 2], got " + str(white_level));
  require(finite(gamma) && gamma > 0.1 && gamma <= 2.0,
          "CameraSettings: gamma must be in (0.1, 2], got " + str(gamma));
  require(finite(full_well_e) && full_well_e >= 10 && full_well_e <= 1e7,
          "CameraSettings: full_well_e must be in [10, 1e7], got " + str(full_well_e));
  require(finite(read_noise_e) && read_noise_e >= 0 && read_noise_e <= full_well_e,
          "CameraSettings: read_noise_e must be in [0, full_well_e], got " + str(read_noise_e));
  require(finite(blur_sigma_px) && blur_sigma_px >= 0 && blur_sigma_px <= 10,
          "CameraSettings: blur_sigma_px must be in [0, 10], got " + str(blur_sigma_px));
  require(supersampling >= 1 && supersampling <= 8,
          "CameraSettings: supersampling must be in [1, 8], got " + std::to_string(supersampling));
}

namespace detail {

cv::Matx34d PinholeCamera::P() const {
  cv::Matx34d Rt;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Rt(r, c) = R_cw(r, c);
    Rt(r, 3) = t_cw[r];
  }
  return K * Rt;
}

cv::Point2d PinholeCamera::projectIdeal(const cv::Vec3d& X) const {
  const cv::Vec3d x = K * (R_cw * X + t_cw);
  return {x[0] / x[2], x[1] / x[2]};
}

cv::Point2d PinholeCamera::distort(const cv::Point2d& p) const {
  if (k1 == 0.0) return p;
  // OpenCV's model with D = (k1, 0, 0, 0, 0) on normalised coordinates.
  const double x = (p.x - K(0, 2)) / K(0, 0), y = (p.y - K(1, 2)) / K(1, 1);
  const double f = 1.0 + k1 * (x * x + y * y);
  return {K(0, 0) * x * f + K(0, 2), K(1, 1) * y * f + K(1, 2)};
}

cv::Point2d PinholeCamera::projectDelivered(const cv::Vec3d& X) const {
  return distort(projectIdeal(X));
}

std::array<PinholeCamera, 2> rigCameras(const RigOptions& rig) {
  const double pan = deg2rad(rig.pan_deg), tilt = deg2rad(rig.tilt_deg);
  // world_from_head: pan about world Z, then tilt about the panned head's Y axis. A positive
  // rotation about +Y (left) turns +X towards -Z, so looking down (tilt_deg < 0) is the
  // rotation angle -tilt.
  const cv::Matx33d R_wh = rotZ(pan) * rotY(-tilt);
  // head_from_camera: the columns are the camera's x (right = -Y), y (down = -Z) and
  // z (forward = +X) axes in head coordinates.
  const cv::Matx33d R_hc(0, 0, 1, -1, 0, 0, 0, -1, 0);
  const cv::Matx33d R_cw = (R_wh * R_hc).t();
  const double cx = 0.5 * (rig.image_size.width - 1), cy = 0.5 * (rig.image_size.height - 1);
  const cv::Matx33d K(rig.focal_px, 0, cx, 0, rig.focal_px, cy, 0, 0, 1);
  std::array<PinholeCamera, 2> cams;
  for (int i = 0; i < 2; ++i) {
    // Left camera baseline/2 to the left (+Y of the head), right camera to the right.
    const double side = i == 0 ? 0.5 * rig.baseline_m : -0.5 * rig.baseline_m;
    PinholeCamera& c = cams[i];
    c.K = K;
    c.R_cw = R_cw;
    c.centre = rig.head_position + R_wh * cv::Vec3d(0, side, 0);
    c.t_cw = -(R_cw * c.centre);
    c.size = rig.image_size;
    c.k1 = rig.k1;
  }
  return cams;
}

}  // namespace detail

camera::StereoCalibration rigCalibration(const RigOptions& rig) {
  rig.check();
  const auto cams = detail::rigCameras(rig);
  camera::StereoCalibration calib;
  calib.P_L = cams[0].P();
  calib.P_R = cams[1].P();
  calib.image_size = rig.image_size;
  if (rig.k1 != 0.0) {
    for (int i = 0; i < 2; ++i) {
      camera::Lens lens;
      lens.K = cams[i].K;
      lens.D = (cv::Mat_<double>(1, 5) << rig.k1, 0, 0, 0, 0);
      (i == 0 ? calib.lens_L : calib.lens_R) = lens;
    }
  }
  return calib;
}

roi::DeskGeometry deskGeometry(const DeskLayout& desk) {
  desk.check();
  // Marker frame: origin at ArUco corner 0, which lies at world (cx + s/2, cy + s/2); u runs
  // along corner 0 -> 1 (world -Y), v along corner 0 -> 3 (world -X).
  const double s = desk.marker_size_m;
  const double ox = desk.marker_centre.x + 0.5 * s, oy = desk.marker_centre.y + 0.5 * s;
  auto uv = [&](double x, double y) { return cv::Point2d(oy - y, ox - x); };
  roi::DeskGeometry g;
  g.marker_id = desk.marker_id;
  g.marker_size_m = s;
  g.desk_corners_uv = {uv(desk.x_far, desk.y_left), uv(desk.x_far, desk.y_right),
                       uv(desk.x_near, desk.y_right), uv(desk.x_near, desk.y_left)};
  return g;
}

}  // namespace rovis::sim
