// Lighting baked into the face textures (linear, Lambertian).
//
// Two sources, each split into a direct and a diffuse share:
//  * a ceiling lamp 2.2 m above the desk centre: E = I cos(theta) / d^2 (70 %) plus a diffuse
//    room share (30 %) that is weaker on vertical (x 0.6) and downward faces;
//  * daylight from a window on the +Y side: a directional component from +Y, 40 deg above the
//    horizon (55 %), plus a diffuse sky share (45 %) favouring faces turned to the window;
//    both scaled by g(y) = 1 + window_gradient * (y - y_mid) / desk_width (brighter near it).
// Scaling: the mean UNSHADOWED illuminance over the desk top (a lux meter on the empty desk)
// equals `lux`, split (1 - daylight_fraction) : daylight_fraction between lamp and window, so
// the number does not depend on what lies on the desk.
// Cast shadows: every up-facing face (desk top, covers, sheets, the marker paper, the floor)
// receives the shadows of all other objects' hulls, projected from the lamp point or along the
// daylight direction onto its plane and softened by a Gaussian (2.5 mm lamp, 4 mm daylight);
// shadowed texels keep the diffuse share. The desk top also gets a soft contact darkening of
// the diffuse share around object footprints (ambient occlusion, sigma 8 mm).
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sim/internal.h"

namespace rovis::sim::detail {
namespace {

struct Lights {
  cv::Vec3d lamp;
  double lamp_direct = 0, lamp_diffuse = 0;
  cv::Vec3d sun, sky;  // unit vectors towards the window light and the bright sky
  double sun_direct = 0, sky_diffuse = 0;
  double grad = 0, y_mid = 0, y_span = 1;
  double to_linear = 0;  // lux -> linear sensor value (for albedo 1)

  double g(double y) const { return std::clamp(1.0 + grad * (y - y_mid) / y_span, 0.05, 3.0); }
  static double lampDiffuse(const cv::Vec3d& n) { return 0.6 + 0.4 * n[2]; }
  double skyDiffuse(const cv::Vec3d& n) const {
    return (1.0 + n.dot(sky)) / (1.0 + sky[2]);  // 1 for an up-facing face
  }
};

Lights makeLights(const DeskLayout& d, const Illumination& light, const CameraSettings& cam) {
  Lights L;
  L.lamp = {0.5 * (d.x_near + d.x_far), 0.5 * (d.y_right + d.y_left), d.top_z + 2.2};
  L.sun = cv::normalize(cv::Vec3d(0.15, std::cos(deg2rad(40)), std::sin(deg2rad(40))));
  L.sky = cv::normalize(cv::Vec3d(0, 0.6, 0.8));
  L.grad = light.window_gradient;
  L.y_mid = 0.5 * (d.y_left + d.y_right);
  L.y_span = d.y_left - d.y_right;
  // Means over the desk top of the unit-intensity direct lamp term and of g.
  double m_lamp = 0, m_g = 0;
  const int nx = 48, ny = 64;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const cv::Vec3d p(d.x_near + (i + 0.5) * (d.x_far - d.x_near) / nx,
                        d.y_right + (j + 0.5) * (d.y_left - d.y_right) / ny, d.top_z);
      const cv::Vec3d r = L.lamp - p;
      const double dist = cv::norm(r);
      m_lamp += r[2] / (dist * dist * dist);
      m_g += L.g(p[1]);
    }
  }
  m_lamp /= nx * ny;
  m_g /= nx * ny;
  const double f = light.daylight_fraction, lux = light.lux;
  L.lamp_direct = 0.7 * (1 - f) * lux / m_lamp;
  L.lamp_diffuse = 0.3 * (1 - f) * lux;
  L.sun_direct = 0.55 * f * lux / (L.sun[2] * m_g);
  L.sky_diffuse = 0.45 * f * lux / m_g;
  L.to_linear = cam.white_level / (0.85 * cam.reference_lux);
  return L;
}

// Convex hull of an occluder's part above the receiver plane n.X = d0, projected onto that
// plane (from the lamp when `point`, else along -dir), in the face's texel coordinates.
bool shadowPolygon(const Occluder& occ, const Face& f, const cv::Vec3d& light, bool point,
                   std::vector<cv::Point2f>* out) {
  const cv::Vec3d n = f.normal;
  const double d0 = n.dot(f.origin);
  std::vector<cv::Vec3d> pts;
  const auto& P = occ.points;
  bool any_above = false;
  for (const auto& p : P) {
    const double h = n.dot(p) - d0;
    if (h > 1e-6) any_above = true;
    if (h >= -1e-9) pts.push_back(p);
  }
  if (!any_above) return false;
  // Segments between hull points that cross the plane add the hull's cross-section.
  for (size_t i = 0; i < P.size(); ++i) {
    for (size_t j = i + 1; j < P.size(); ++j) {
      const double hi = n.dot(P[i]) - d0, hj = n.dot(P[j]) - d0;
      if ((hi > 0) != (hj > 0) && std::abs(hi - hj) > 1e-12)
        pts.push_back(P[i] + (P[j] - P[i]) * (hi / (hi - hj)));
    }
  }
  const double cols = f.albedo.cols, rows = f.albedo.rows;
  const double uu = f.u.dot(f.u), vv = f.v.dot(f.v);
  std::vector<cv::Point2f> q;
  for (const auto& p : pts) {
    cv::Vec3d x;
    if (point) {
      const double hl = n.dot(light) - d0, hp = n.dot(p) - d0;
      if (hl <= hp + 1e-6) return false;  // at or above the lamp: no sensible shadow
      x = light + (p - light) * (hl / (hl - hp));
    } else {
      const double nd = n.dot(light);
      if (nd <= 1e-6) return false;
      x = p - light * ((n.dot(p) - d0) / nd);
    }
    const cv::Vec3d r = x - f.origin;
    const double a = r.dot(f.u) / uu * cols - 0.5, b = r.dot(f.v) / vv * rows - 0.5;
    q.emplace_back(static_cast<float>(std::clamp(a, -1e5, 1e5)),
                   static_cast<float>(std::clamp(b, -1e5, 1e5)));
  }
  cv::convexHull(q, *out);
  return out->size() >= 3;
}

// Shadow mask (1 = fully shadowed) of a receiver face for one light; empty when unshadowed.
cv::Mat shadowMask(const World& w, const Face& f, const cv::Vec3d& light, bool point,
                   double soft_m) {
  cv::Mat mask;
  std::vector<cv::Point2f> hull;
  const cv::Rect2f tex(-2.f, -2.f, f.albedo.cols + 4.f, f.albedo.rows + 4.f);
  for (const auto& occ : w.occluders) {
    if (occ.owner == f.owner) continue;
    if (!shadowPolygon(occ, f, light, point, &hull)) continue;
    const cv::Rect2f bb = cv::boundingRect(hull);
    if ((bb & tex).area() <= 0) continue;
    if (mask.empty()) mask = cv::Mat::zeros(f.albedo.size(), CV_8U);
    std::vector<cv::Point> ip;
    for (const auto& p : hull) ip.emplace_back(cvRound(p.x * 16), cvRound(p.y * 16));
    cv::fillConvexPoly(mask, ip, cv::Scalar(255), cv::LINE_AA, 4);
  }
  if (mask.empty()) return mask;
  cv::Mat m;
  mask.convertTo(m, CV_32F, 1.0 / 255);
  const double texel = cv::norm(f.u) / f.albedo.cols;
  const double sigma = soft_m / texel;
  if (sigma > 0.3) cv::GaussianBlur(m, m, cv::Size(0, 0), sigma);
  return m;
}

// Soft darkening of the desk top's diffuse light around object footprints, 1 = no change.
cv::Mat ambientOcclusion(const Scene& scene, const Face& f) {
  const int step = 4;  // computed at 4 texels per cell, then interpolated
  const cv::Size small((f.albedo.cols + step - 1) / step, (f.albedo.rows + step - 1) / step);
  cv::Mat m = cv::Mat::zeros(small, CV_32F);
  const double uu = f.u.dot(f.u), vv = f.v.dot(f.v);
  bool any = false;
  for (const auto& o : scene.objects) {
    if (o.rests_on >= 0 || std::abs(o.base_z - scene.desk.top_z) > 1e-3) continue;
    const double weight = std::clamp(o.height_m / 0.03, 0.1, 1.0);
    Footprint fp = footprintOf(o);
    if (o.kind == ObjectKind::kMug) fp.hl = fp.hw = kMugRadius;
    std::vector<cv::Point> poly;
    for (const auto& c : fp.corners()) {
      const cv::Vec3d r = cv::Vec3d(c.x, c.y, scene.desk.top_z) - f.origin;
      const double a = (r.dot(f.u) / uu * f.albedo.cols - 0.5) / step;
      const double b = (r.dot(f.v) / vv * f.albedo.rows - 0.5) / step;
      poly.emplace_back(cvRound(a * 16), cvRound(b * 16));
    }
    cv::Mat one = cv::Mat::zeros(small, CV_32F);
    cv::fillConvexPoly(one, poly, cv::Scalar(weight), cv::LINE_AA, 4);
    cv::max(m, one, m);
    any = true;
  }
  if (!any) return {};
  const double texel = cv::norm(f.u) / f.albedo.cols;
  cv::GaussianBlur(m, m, cv::Size(0, 0), 0.008 / (texel * step));
  m = 1.0 - 0.45 * m;
  cv::Mat full;
  cv::resize(m, full, f.albedo.size(), 0, 0, cv::INTER_LINEAR);
  return full;
}

void bakeFace(Face& f, const Lights& L, const cv::Mat& lamp_shadow, const cv::Mat& sun_shadow,
              const cv::Mat& ao) {
  const int W = f.albedo.cols, H = f.albedo.rows;
  f.lit = f.albedo;  // in place: the albedo is not needed after baking
  const cv::Vec3d du = f.u / W, dv = f.v / H;
  const cv::Vec3d p00 = f.origin + 0.5 * du + 0.5 * dv;
  const bool lamp_on = L.lamp_direct > 0 || L.lamp_diffuse > 0;
  const bool sun_on = L.sun_direct > 0 || L.sky_diffuse > 0;
  for (int b = 0; b < H; ++b) {
    const cv::Vec3f* alb = f.albedo.ptr<cv::Vec3f>(b);
    cv::Vec3f* out = f.lit.ptr<cv::Vec3f>(b);
    const float* ls = lamp_shadow.empty() ? nullptr : lamp_shadow.ptr<float>(b);
    const float* ss = sun_shadow.empty() ? nullptr : sun_shadow.ptr<float>(b);
    const float* oc = ao.empty() ? nullptr : ao.ptr<float>(b);
    cv::Vec3d p = p00 + dv * b;
    for (int a = 0; a < W; ++a, p += du) {
      cv::Vec3d n = f.normal;
      if (f.cylinder) {
        const cv::Vec2d r(p[0] - f.axis.x, p[1] - f.axis.y);
        const double len = std::hypot(r[0], r[1]);
        if (len > 1e-9) n = cv::Vec3d(r[0] / len, r[1] / len, 0);
      }
      const double occl = oc ? oc[a] : 1.0;
      double E = 0;
      if (lamp_on) {
        const cv::Vec3d r = L.lamp - p;
        const double d2 = r.dot(r);
        const double cosv = n.dot(r) / std::sqrt(d2);
        double direct = cosv > 0 ? L.lamp_direct * cosv / d2 : 0.0;
        if (ls) direct *= 1.0 - ls[a];
        E += direct + L.lamp_diffuse * Lights::lampDiffuse(n) * occl;
      }
      if (sun_on) {
        const double g = L.g(p[1]);
        const double cosv = n.dot(L.sun);
        double direct = cosv > 0 ? L.sun_direct * cosv * g : 0.0;
        if (ss) direct *= 1.0 - ss[a];
        E += direct + L.sky_diffuse * L.skyDiffuse(n) * g * occl;
      }
      out[a] = alb[a] * static_cast<float>(E * L.to_linear);
    }
  }
}

}  // namespace

void bakeLighting(World& world, const Scene& scene, const Illumination& light,
                  const CameraSettings& camera) {
  const Lights L = makeLights(scene.desk, light, camera);
  for (Face& f : world.faces) {
    cv::Mat lamp_shadow, sun_shadow, ao;
    if (f.receiver) {
      if (L.lamp_direct > 0) lamp_shadow = shadowMask(world, f, L.lamp, true, 0.0025);
      if (L.sun_direct > 0) sun_shadow = shadowMask(world, f, L.sun, false, 0.004);
    }
    if (f.ambient_occlusion) ao = ambientOcclusion(scene, f);
    bakeFace(f, L, lamp_shadow, sun_shadow, ao);
  }
}

float backgroundValue(const Illumination& light, const CameraSettings& camera) {
  // A dim grey room: albedo 0.2 under a third of the desk illuminance.
  return static_cast<float>(0.2 * light.lux / 3.0 * camera.white_level /
                            (0.85 * camera.reference_lux));
}

}  // namespace rovis::sim::detail
