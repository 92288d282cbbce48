#include "roi/stereo_desk.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/rectification.h"
#include "common/error.h"
#include "roi/marker_roi.h"

namespace rovis::roi {

void StereoDeskOptions::check() const {
  const bool ok = working_width_px >= 64 && working_width_px <= 4096 && min_depth_m > 0 &&
                  std::isfinite(max_depth_m) && max_depth_m > min_depth_m && block_px >= 3 && block_px <= 21 && block_px % 2 == 1 &&
                  inlier_disparity_px > 0 && inlier_disparity_px <= 10 && ransac_iterations >= 1 &&
                  ransac_iterations <= 100000 && min_inlier_fraction > 0 && min_inlier_fraction <= 1 &&
                  max_layer_tilt_deg > 0 && max_layer_tilt_deg < 90 && max_tilt_from_z_deg > 0 &&
                  max_tilt_from_z_deg <= 90 && min_layer_gap_m >= 0 &&
                  min_layer_gap_m < max_object_height_m && max_object_height_m > 0 &&
                  max_object_height_m <= 1 && max_view_angle_deg > 0 && max_view_angle_deg < 90 &&
                  min_region_area_m2 >= 0 && std::isfinite(min_region_area_m2) &&
                  min_region_solid_angle_sr >= 0 && min_region_solid_angle_sr < 12.6;
  if (!ok) throw Error(ErrorCode::kBadArgument, "stereo desk options out of range");
}

cv::Matx33d StereoDesk::imageFromPlane(const cv::Matx34d& P) const {
  const cv::Matx43d A(e1[0], e2[0], origin[0],  //
                      e1[1], e2[1], origin[1],  //
                      e1[2], e2[2], origin[2],  //
                      0, 0, 1);
  return P * A;
}

namespace {

struct Point3 {
  cv::Vec3d X;      // world
  double tol;       // inlier band in metres at this point's depth
  double weight;    // image-centre weight
  cv::Point px;     // rectified working pixel
};

struct PlaneFit {
  cv::Vec3d n;
  double d = 0;
};

double weightOf(const std::vector<Point3>& pts, const PlaneFit& p) {
  double s = 0;
  for (const Point3& q : pts)
    if (std::abs(p.n.dot(q.X) - p.d) < q.tol) s += q.weight;
  return s;
}

// Least squares plane of the points within `band` times their inlier band of `p`; the normal
// keeps p's orientation.
std::optional<PlaneFit> refit(const std::vector<Point3>& pts, const PlaneFit& p, double band) {
  auto in = [&](const Point3& q) { return std::abs(p.n.dot(q.X) - p.d) < band * q.tol; };
  cv::Vec3d c(0, 0, 0);
  int n = 0;
  for (const Point3& q : pts)
    if (in(q)) {
      c += q.X;
      ++n;
    }
  if (n < 3) return std::nullopt;
  c *= 1.0 / n;
  cv::Matx33d C = cv::Matx33d::zeros();
  for (const Point3& q : pts)
    if (in(q)) {
      const cv::Vec3d v = q.X - c;
      C += v * v.t();
    }
  cv::Matx31d w;
  cv::Matx33d V;
  cv::eigen(C, w, V);
  cv::Vec3d nn(V(2, 0), V(2, 1), V(2, 2));  // smallest eigenvalue's vector
  if (nn.dot(p.n) < 0) nn = -nn;
  nn *= 1.0 / cv::norm(nn);
  return PlaneFit{nn, nn.dot(c)};
}

}  // namespace

double levelAngle(const cv::Vec3d& normal, const cv::Vec3d& towards_camera, bool camera_world) {
  cv::Vec3d n = normal * (1.0 / cv::norm(normal));
  if (!camera_world) return std::acos(std::min(1.0, std::abs(n[2])));
  if (n.dot(towards_camera) < 0) n = -n;
  // Up, in the camera's frame (x right, y down in the image, z along the optical axis), for a
  // camera without roll pitched down by t in [0, 90] degrees: (0, -cos t, -sin t). The nearest
  // of those directions to n is n's projection onto the y-z plane, clamped to that quarter.
  const double py = std::min(0.0, n[1]), pz = std::min(0.0, n[2]);
  const double len = std::hypot(py, pz);
  if (!(len > 0)) return CV_PI / 2;  // n has no part pointing up at any pitch
  return std::acos(std::clamp((n[1] * py + n[2] * pz) / len, -1.0, 1.0));
}

StereoDesk deskFromStereo(const cv::Mat& grey_L, const cv::Mat& grey_R,
                          const camera::StereoCalibration& calib, const StereoDeskOptions& o) {
  o.check();

  // 1. Rectified, scaled images and their disparities (the calibration and the images are
  // checked there).
  const camera::RectifiedPair rp = camera::rectifyPair(grey_L, grey_R, calib, o.working_width_px);
  const cv::Size size = rp.size;
  const double fb = rp.fb;
  const cv::Mat disp = camera::semiGlobalDisparities(rp, 0.0, std::ceil(fb / o.min_depth_m), o.block_px);

  // 2. World points.
  const cv::Vec3d C_L = rp.centre_L;
  const double half_diag = 0.5 * std::hypot(size.width, size.height);
  std::vector<Point3> pts;
  const int step = 2;
  for (int y = 0; y < disp.rows; y += step)
    for (int x = 0; x < disp.cols; x += step) {
      const double d = disp.at<float>(y, x);
      if (!(d >= 0.5)) continue;  // no match (NaN), or at infinity
      const double z = fb / d;
      if (z > o.max_depth_m) continue;  // the room beyond, or no real match
      const cv::Vec3d X = rp.world(x, y, d);
      const double r = std::hypot(x - 0.5 * size.width, y - 0.5 * size.height) / half_diag;
      pts.push_back({X, o.inlier_disparity_px * z * z / fb, 1.0 - 0.75 * r * r, {x, y}});
    }
  const int matched = static_cast<int>(pts.size());
  const int min_points = 200;
  if (matched < min_points)
    throw Error(ErrorCode::kNotFound, "too little texture to match the stereo pair (" +
                                          std::to_string(matched) + " points)");
  double total_weight = 0;
  for (const Point3& q : pts) total_weight += q.weight;

  // RANSAC over a subset (every k-th point), then least squares on all.
  std::vector<Point3> subset;
  const size_t every = std::max<size_t>(1, pts.size() / 3000);
  for (size_t i = 0; i < pts.size(); i += every) subset.push_back(pts[i]);
  double subset_weight = 0;
  for (const Point3& q : subset) subset_weight += q.weight;
  cv::RNG rng(o.seed);
  const double cos_view = std::cos(o.max_view_angle_deg * CV_PI / 180.0);
  // The planes that hold enough points, one after another (each search on the points the
  // planes before it leave); the desk is the nearest of them (the floor and walls lie beyond
  // it, a book's top is handled below).
  auto ransac = [&](const std::vector<Point3>& set, double* best_w) {
    PlaneFit best;
    *best_w = -1;
    if (set.size() < 3) return best;
    for (int it = 0; it < o.ransac_iterations; ++it) {
      const Point3& a = set[rng.uniform(0, static_cast<int>(set.size()))];
      const Point3& b2 = set[rng.uniform(0, static_cast<int>(set.size()))];
      const Point3& c = set[rng.uniform(0, static_cast<int>(set.size()))];
      cv::Vec3d n = (b2.X - a.X).cross(c.X - a.X);
      const double nn = cv::norm(n);
      if (nn < 1e-6) continue;
      n *= 1.0 / nn;
      const cv::Vec3d centre = (a.X + b2.X + c.X) * (1.0 / 3);
      cv::Vec3d view = C_L - centre;
      view *= 1.0 / cv::norm(view);
      if (n.dot(view) < 0) n = -n;
      if (n.dot(view) < cos_view) continue;  // seen edge-on
      const PlaneFit p{n, n.dot(a.X)};
      const double w = weightOf(set, p);
      if (w > *best_w) {
        *best_w = w;
        best = p;
      }
    }
    return best;
  };
  std::vector<PlaneFit> planes;
  {
    std::vector<Point3> rest = subset;
    for (int k = 0; k < 4; ++k) {
      double w = 0;
      const PlaneFit p = ransac(rest, &w);
      if (w < o.min_inlier_fraction * subset_weight) break;
      planes.push_back(p);
      std::vector<Point3> next;
      for (const Point3& q : rest)
        if (std::abs(p.n.dot(q.X) - p.d) >= q.tol) next.push_back(q);
      rest.swap(next);
    }
  }
  if (planes.empty())
    throw Error(ErrorCode::kNotFound, "no plane in the stereo pair holds enough points for a desk");
  // 3. The desk carries the objects, it does not lie on anything: a plane with another plane
  // parallel under it is a book's top. Of the others the nearest level one is the desk.
  std::vector<cv::Vec3d> centres;
  for (PlaneFit& p : planes) {
    for (int k = 0; k < 3; ++k)
      if (auto q = refit(pts, p, 1.0)) p = *q;
    cv::Vec3d c(0, 0, 0);
    int n = 0;
    for (const Point3& q : pts)
      if (std::abs(p.n.dot(q.X) - p.d) < q.tol) {
        c += q.X;
        ++n;
      }
    centres.push_back(c * (1.0 / std::max(1, n)));
  }
  // Plane i lies on plane j: j is parallel to it within max_layer_tilt_deg and under its
  // centre by more than min_layer_gap_m (distinct surfaces) and at most max_object_height_m.
  const double cos_par = std::cos(o.max_layer_tilt_deg * CV_PI / 180.0);
  std::vector<bool> carries(planes.size(), true);
  for (size_t i = 0; i < planes.size(); ++i)
    for (size_t j = 0; j < planes.size(); ++j) {
      if (i == j || std::abs(planes[i].n.dot(planes[j].n)) < cos_par) continue;
      // Height of i's centre above j, on j's side of the camera.
      const double h = planes[j].n.dot(centres[i]) - planes[j].d;
      if (h > o.min_layer_gap_m && h < o.max_object_height_m) carries[i] = false;
    }
  // World = robot base: its Z axis is the vertical (a chessboard lying on the desk as the world
  // frame gives the same axis), and a desk is level: only planes within max_tilt_from_z_deg of
  // it can be the desk (walls and the desk's front face cannot). Of those, one that lies on no
  // other is preferred. A world that is the left camera's frame says nothing of the vertical
  // (levelAngle).
  const bool camera_world = camera::StereoCalibration::isCameraFrame(calib.P_L);
  const double max_tilt = o.max_tilt_from_z_deg * CV_PI / 180.0;
  int chosen = -1;
  for (int pass = 0; pass < 2 && chosen < 0; ++pass)
    for (size_t i = 0; i < planes.size(); ++i) {
      if (levelAngle(planes[i].n, C_L - centres[i], camera_world) > max_tilt ||
          (pass == 0 && !carries[i]))
        continue;
      const PlaneFit& p = planes[i];
      if (chosen < 0 || p.n.dot(C_L) - p.d < planes[chosen].n.dot(C_L) - planes[chosen].d)
        chosen = static_cast<int>(i);
    }
  if (chosen < 0)
    throw Error(ErrorCode::kNotFound,
                "no level plane in the stereo pair (the desk must be within " +
                    std::to_string(static_cast<int>(o.max_tilt_from_z_deg)) +
                    (camera_world ? " degrees of level, the camera looking at it from above)"
                                  : " degrees of level, world Z up)"));
  PlaneFit best = planes[chosen];
  // The desk's own points, in a band half as wide: books' edges and side faces out. (A fit of
  // d = a x + b y + c in rectified disparity, where the matcher's error lives, was no better:
  // 0.52 against 0.46 degrees mean normal error on simulated scenes 1-100.)
  for (int k = 0; k < 3; ++k)
    if (auto q = refit(pts, best, 0.5)) best = *q;
  double ss = 0;
  int on = 0;
  for (const Point3& q : pts) {
    const double h = best.n.dot(q.X) - best.d;
    if (std::abs(h) < q.tol) {
      ss += h * h;
      ++on;
    }
  }
  const int grid = ((size.width + step - 1) / step) * ((size.height + step - 1) / step);
  if (on < o.min_plane_fraction * grid ||
      weightOf(pts, best) < 0.5 * o.min_inlier_fraction * total_weight)
    throw Error(ErrorCode::kNotFound, "the level plane in the stereo pair covers too little of the "
                                      "image for a desk");

  // 4. The desk region: the largest connected set of points on the plane or on objects on it.
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  for (const Point3& q : pts) {
    const double h = best.n.dot(q.X) - best.d;
    if (h > -q.tol && h < o.max_object_height_m)
      cv::rectangle(mask, cv::Rect(q.px.x, q.px.y, step, step), 255, cv::FILLED);
  }
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
  cv::Mat labels, stats, centroids;
  const int nl = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  int largest = -1;
  for (int l = 1; l < nl; ++l)
    if (largest < 0 || stats.at<int>(l, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA))
      largest = l;
  if (largest < 0) throw Error(ErrorCode::kNotFound, "the desk region found in stereo is empty");
  std::vector<cv::Point> region;
  cv::findNonZero(labels == largest, region);
  std::vector<cv::Point> hull;
  cv::convexHull(region, hull);
  // The region's solid angle (its rectified pixel area over the squared focal length): how much
  // of the view the desk fills, whatever the lens.
  const double f_rect = 1.0 / std::abs(rp.rect_inv(0, 0));
  const double solid_angle = cv::contourArea(hull) / (f_rect * f_rect);
  if (!(solid_angle >= o.min_region_solid_angle_sr)) {
    char what[160];
    std::snprintf(what, sizeof what, "the level plane in the stereo pair is too small for a desk (%.3f sr of the "
                  "view, %.3f needed; a book on a desk without texture?)", solid_angle, o.min_region_solid_angle_sr);
    throw Error(ErrorCode::kNotFound, what);
  }

  StereoDesk desk;
  desk.n = best.n;
  desk.d = best.d;
  desk.matched_points = matched;
  desk.plane_points = on;
  desk.rms_m = std::sqrt(ss / std::max(1, on));
  // Plane frame: e1 along the rectified rows as seen on the plane.
  cv::Vec3d row = rp.left_to_world * (rp.rect_to_left * cv::Vec3d(1, 0, 0));
  row -= desk.n * row.dot(desk.n);
  desk.e1 = row * (1.0 / cv::norm(row));
  desk.e2 = desk.n.cross(desk.e1);
  const cv::Matx33d to_cam = rp.rect_to_left * rp.rect_inv;  // rectified pixel -> left camera ray
  auto onPlane = [&](const cv::Point2d& px, cv::Vec3d* X) {
    const cv::Vec3d ray = rp.left_to_world * (to_cam * cv::Vec3d(px.x, px.y, 1.0));
    const double den = desk.n.dot(ray);
    if (std::abs(den) < 1e-12) return false;
    const double lambda = (desk.d - desk.n.dot(C_L)) / den;
    if (!(lambda > 0)) return false;
    *X = C_L + ray * lambda;
    return true;
  };
  cv::Vec3d c(0, 0, 0);
  int nc = 0;
  for (const Point3& q : pts)
    if (std::abs(best.n.dot(q.X) - best.d) < q.tol && labels.at<int>(q.px) == largest) {
      c += q.X;
      ++nc;
    }
  if (nc == 0) throw Error(ErrorCode::kNotFound, "the desk region found in stereo is empty");
  c *= 1.0 / nc;
  desk.origin = c - desk.n * (desk.n.dot(c) - desk.d);
  for (const cv::Point& h : hull) {
    cv::Vec3d X;
    if (!onPlane(cv::Point2d(h.x, h.y), &X)) continue;
    const cv::Vec3d v = X - desk.origin;
    desk.polygon.emplace_back(v.dot(desk.e1), v.dot(desk.e2));
  }
  if (desk.polygon.size() < 3)
    throw Error(ErrorCode::kNotFound, "the desk region found in stereo is empty");
  double area_m2 = 0;  // shoelace, the polygon is convex
  for (size_t i = 0; i < desk.polygon.size(); ++i) {
    const cv::Point2d& a = desk.polygon[i];
    const cv::Point2d& b = desk.polygon[(i + 1) % desk.polygon.size()];
    area_m2 += 0.5 * (a.x * b.y - b.x * a.y);
  }
  area_m2 = std::abs(area_m2);
  if (!(area_m2 >= o.min_region_area_m2)) {
    char what[160];
    std::snprintf(what, sizeof what, "the level plane in the stereo pair is too small for a desk (%.2f m^2; a book "
                  "on a desk without texture?)", area_m2);
    throw Error(ErrorCode::kNotFound, what);
  }
  return desk;
}

ImageRoi stereoDeskRoi(const StereoDesk& desk, const camera::StereoCalibration& calib, bool left,
                       double margin_px) {
  const cv::Matx34d& P = left ? calib.P_L : calib.P_R;
  std::vector<cv::Point2d> ideal;
  for (const cv::Point2d& uv : desk.polygon)
    ideal.push_back(camera::StereoCalibration::project(P, desk.toWorld(uv)));
  const std::vector<cv::Point2d> px = left ? calib.distortLeft(ideal) : calib.distortRight(ideal);
  ImageRoi roi = polygonRoi(px, calib.image_size, margin_px, 0.0);
  roi.image_from_desk = desk.imageFromPlane(P);
  return roi;
}

}  // namespace rovis::roi
