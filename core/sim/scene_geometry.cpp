// Footprints on the desk plane and validation of (possibly hand-built) scenes.
#include <algorithm>
#include <cmath>

#include "sim/internal.h"

namespace rovis::sim::detail {

std::array<cv::Point2d, 4> Footprint::corners() const {
  const cv::Point2d ex(std::cos(yaw_rad) * hl, std::sin(yaw_rad) * hl);
  const cv::Point2d ey(-std::sin(yaw_rad) * hw, std::cos(yaw_rad) * hw);
  return {c + ex + ey, c - ex + ey, c - ex - ey, c + ex - ey};
}

Footprint footprintOf(const DeskObject& o) {
  Footprint f;
  f.c = o.centre;
  f.yaw_rad = deg2rad(o.yaw_deg);
  if (o.kind == ObjectKind::kMug) {
    // A square around the body and the handle, whatever the handle direction.
    f.yaw_rad = 0;
    f.hl = f.hw = kMugRadius + kMugHandleReach;
  } else {
    f.hl = 0.5 * o.length_m;
    f.hw = 0.5 * o.width_m;
  }
  return f;
}

Footprint markerPaper(const DeskLayout& desk) {
  Footprint f;
  f.c = desk.marker_centre;
  f.hl = f.hw = 0.5 * kMarkerPaperScale * desk.marker_size_m;
  return f;
}

namespace {

void projectOnto(const std::array<cv::Point2d, 4>& q, const cv::Point2d& axis, double* lo,
                 double* hi) {
  *lo = 1e300;
  *hi = -1e300;
  for (const auto& p : q) {
    const double d = p.dot(axis);
    *lo = std::min(*lo, d);
    *hi = std::max(*hi, d);
  }
}

}  // namespace

bool closerThan(const Footprint& a, const Footprint& b, double gap) {
  const auto qa = a.corners(), qb = b.corners();
  const double yaws[2] = {a.yaw_rad, b.yaw_rad};
  for (double yaw : yaws) {
    for (int k = 0; k < 2; ++k) {
      const double ang = yaw + k * 0.5 * kPi;
      const cv::Point2d axis(std::cos(ang), std::sin(ang));
      double alo, ahi, blo, bhi;
      projectOnto(qa, axis, &alo, &ahi);
      projectOnto(qb, axis, &blo, &bhi);
      if (blo - ahi >= gap || alo - bhi >= gap) return false;  // separated by at least gap
    }
  }
  return true;
}

bool insideDesk(const Footprint& f, const DeskLayout& desk, double margin) {
  for (const auto& p : f.corners()) {
    if (p.x < desk.x_near + margin || p.x > desk.x_far - margin) return false;
    if (p.y < desk.y_right + margin || p.y > desk.y_left - margin) return false;
  }
  return true;
}

std::array<cv::Vec3d, 4> topCorners(const DeskObject& o) {
  Footprint f = footprintOf(o);
  if (o.kind == ObjectKind::kMug) f.hl = f.hw = kMugRadius;
  const auto q = f.corners();
  const double z = o.base_z + o.height_m;
  std::array<cv::Vec3d, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = {q[i].x, q[i].y, z};
  return out;
}

void checkScene(const Scene& scene) {
  scene.desk.check();
  const int n = static_cast<int>(scene.objects.size());
  require(n <= 200, "Scene: at most 200 objects, got " + std::to_string(n));
  for (int i = 0; i < n; ++i) {
    const DeskObject& o = scene.objects[i];
    const std::string what = "Scene: object " + std::to_string(i);
    require(std::isfinite(o.centre.x) && std::isfinite(o.centre.y) && std::isfinite(o.yaw_deg) &&
                std::isfinite(o.base_z),
            what + " has a non-finite pose");
    if (o.kind != ObjectKind::kMug) {
      require(o.length_m > 0 && o.width_m > 0 && o.height_m > 0 && o.length_m <= 5 &&
                  o.width_m <= 5 && o.height_m <= 2,
              what + " needs 0 < length_m, width_m <= 5 and 0 < height_m <= 2");
    }
    require(o.rests_on >= -1 && o.rests_on < n && o.rests_on != i,
            what + " rests_on must be -1 or the index of another object");
  }
}

}  // namespace rovis::sim::detail
