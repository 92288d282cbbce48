// Z-buffered rasterisation of textured planar faces.
//
// Per face: back-face cull, clip against the near plane, project, then for every pixel centre
// of the (convex) projected polygon test depth and sample the lit texture through the
// image -> texel homography (bilinear). A pixel belongs to a face when its centre lies inside
// the exact projected polygon, so edges are unbiased; anti-aliasing comes from supersampling.
// For a planar face 1/Z is affine in (u, v), so the depth test costs one add per pixel.
// Faces are drawn objects first, room last, so most hidden pixels fail the depth test before
// any texture is read. The image is processed in strips of supersampled rows that are
// box-averaged (INTER_AREA) into the output right away: the buffers stay in cache and no
// 40 MB supersampled frame is ever allocated (page faults dominated the first version).
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sim/internal.h"

namespace rovis::sim::detail {
namespace {

constexpr double kNear = 0.01;  // metres

std::vector<cv::Vec3d> clipNear(const std::vector<cv::Vec3d>& poly) {
  std::vector<cv::Vec3d> out;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const cv::Vec3d& a = poly[i];
    const cv::Vec3d& b = poly[(i + 1) % n];
    const bool ina = a[2] >= kNear, inb = b[2] >= kNear;
    if (ina) out.push_back(a);
    if (ina != inb) out.push_back(a + (b - a) * ((kNear - a[2]) / (b[2] - a[2])));
  }
  return out;
}

inline void sampleBilinear(const cv::Mat& tex, double a, double b, float* dst) {
  const int W = tex.cols, H = tex.rows;
  a = std::clamp(a, 0.0, W - 1.0);
  b = std::clamp(b, 0.0, H - 1.0);
  int ia = static_cast<int>(a), ib = static_cast<int>(b);
  if (ia > W - 2) ia = W - 2;
  if (ib > H - 2) ib = H - 2;
  const float fa = static_cast<float>(a - ia), fb = static_cast<float>(b - ib);
  const float* r0 = tex.ptr<float>(ib) + 3 * ia;
  const float* r1 = tex.ptr<float>(ib + 1) + 3 * ia;
  for (int k = 0; k < 3; ++k) {
    const float top = r0[k] + fa * (r0[k + 3] - r0[k]);
    const float bot = r1[k] + fa * (r1[k + 3] - r1[k]);
    dst[k] = top + fb * (bot - top);
  }
}

// A face projected into the supersampled image, ready to scan.
struct Prepared {
  int face = -1;
  std::vector<double> ea, eb, ec;  // edge half-planes ea x + eb y + ec >= 0 inside
  int y0 = 0, y1 = -1, x0 = 0, x1 = -1;
  cv::Matx33d Hinv;  // image -> texel
  cv::Vec3d g;       // 1/Z = g . (x, y, 1)
};

bool prepare(const Face& f, int fi, const PinholeCamera& cam, const cv::Matx33d& K,
             const cv::Matx33d& Kinv, int W, int H, Prepared* p, double* area) {
  static const std::vector<cv::Point2d> kUnit = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  if (f.lit.empty()) return false;
  if (f.normal.dot(cam.centre - f.origin) <= 1e-12) return false;  // back-facing
  const auto& poly = f.polygon.empty() ? kUnit : f.polygon;
  std::vector<cv::Vec3d> pc;
  pc.reserve(poly.size());
  for (const auto& st : poly)
    pc.push_back(cam.R_cw * (f.origin + st.x * f.u + st.y * f.v) + cam.t_cw);
  pc = clipNear(pc);
  if (pc.size() < 3) return false;
  std::vector<cv::Point2d> px;
  for (const auto& X : pc) {
    const cv::Vec3d h = K * X;
    px.emplace_back(h[0] / h[2], h[1] / h[2]);
  }
  double area2 = 0;
  for (size_t i = 0; i < px.size(); ++i) {
    const auto& a = px[i];
    const auto& b = px[(i + 1) % px.size()];
    area2 += a.x * b.y - b.x * a.y;
  }
  if (std::abs(area2) < 1e-9) return false;
  *area = 0.5 * std::abs(area2);
  const double sgn = area2 > 0 ? 1.0 : -1.0;
  const size_t ne = px.size();
  p->face = fi;
  p->ea.resize(ne);
  p->eb.resize(ne);
  p->ec.resize(ne);
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (size_t i = 0; i < ne; ++i) {
    const auto& a = px[i];
    const auto& b = px[(i + 1) % ne];
    const double dx = b.x - a.x, dy = b.y - a.y;
    p->ea[i] = -dy * sgn;
    p->eb[i] = dx * sgn;
    p->ec[i] = (dy * a.x - dx * a.y) * sgn;
    xmin = std::min(xmin, a.x), xmax = std::max(xmax, a.x);
    ymin = std::min(ymin, a.y), ymax = std::max(ymax, a.y);
  }
  p->y0 = std::max(0, static_cast<int>(std::ceil(std::max(ymin, -1.0))));
  p->y1 = std::min(H - 1, static_cast<int>(std::floor(std::min(ymax, H + 1.0))));
  p->x0 = std::max(0, static_cast<int>(std::ceil(std::max(xmin, -1.0))));
  p->x1 = std::min(W - 1, static_cast<int>(std::floor(std::min(xmax, W + 1.0))));
  if (p->y0 > p->y1 || p->x0 > p->x1) return true;  // counts its area, draws nothing
  // Texel (a, b) -> image: K [R u | R v | R o + t] T, with T mapping texel centres to (s, t).
  const cv::Vec3d cu = cam.R_cw * f.u, cvv = cam.R_cw * f.v;
  const cv::Vec3d co = cam.R_cw * f.origin + cam.t_cw;
  const cv::Matx33d M(cu[0], cvv[0], co[0], cu[1], cvv[1], co[1], cu[2], cvv[2], co[2]);
  const double tw = f.lit.cols, th = f.lit.rows;
  const cv::Matx33d T(1 / tw, 0, 0.5 / tw, 0, 1 / th, 0.5 / th, 0, 0, 1);
  p->Hinv = (K * M * T).inv();
  // 1/Z from the plane n_c . X = d_c in camera coordinates, X = Z K^-1 (x, y, 1).
  const cv::Vec3d nc = cam.R_cw * f.normal;
  p->g = (Kinv.t() * nc) / nc.dot(co);
  return true;
}

}  // namespace

Raster rasterize(const World& world, const PinholeCamera& cam, int ss, float background,
                 const cv::Rect& count_roi) {
  const int W = cam.size.width * ss, H = cam.size.height * ss;
  // Supersampled pixel X covers delivered pixel x = (X + 0.5) / ss - 0.5, so the block
  // average lands on the delivered pixel centre.
  const cv::Matx33d A(ss, 0, 0.5 * (ss - 1), 0, ss, 0.5 * (ss - 1), 0, 0, 1);
  const cv::Matx33d K = A * cam.K;
  const cv::Matx33d Kinv = K.inv();
  const size_t nf = world.faces.size();
  Raster r;
  r.image.create(cam.size, CV_32FC3);
  r.visible_pixels.assign(nf, 0);
  r.inside_pixels.assign(nf, 0);
  r.projected_area.assign(nf, 0.0);

  std::vector<Prepared> faces;
  faces.reserve(nf);
  for (size_t fi = 0; fi < nf; ++fi) {
    Prepared p;
    if (prepare(world.faces[fi], static_cast<int>(fi), cam, K, Kinv, W, H, &p,
                &r.projected_area[fi]) &&
        p.y0 <= p.y1 && p.x0 <= p.x1)
      faces.push_back(std::move(p));
  }

  const int S = ss * std::max(1, 32 / ss);  // strip height, a multiple of ss
  cv::Mat color(S, W, CV_32FC3), inv_depth(S, W, CV_32F), ids(S, W, CV_32S);
  const int cy0 = count_roi.y, cy1 = count_roi.y + count_roi.height - 1;
  const int cx0 = count_roi.x, cx1 = count_roi.x + count_roi.width - 1;
  for (int sy = 0; sy < H; sy += S) {
    const int rows = std::min(S, H - sy);
    color.setTo(cv::Scalar::all(background));
    inv_depth.setTo(cv::Scalar(0));
    ids.setTo(cv::Scalar(-1));
    for (const Prepared& p : faces) {
      const int ya = std::max(p.y0, sy), yb = std::min(p.y1, sy + rows - 1);
      if (ya > yb) continue;
      const Face& f = world.faces[p.face];
      const cv::Matx33d& Hi = p.Hinv;
      const size_t ne = p.ea.size();
      int inside = 0;
      for (int y = ya; y <= yb; ++y) {
        double xl = p.x0, xr = p.x1;
        bool empty = false;
        for (size_t i = 0; i < ne; ++i) {
          const double k = p.eb[i] * y + p.ec[i];
          if (std::abs(p.ea[i]) < 1e-12) {
            if (k < 0) empty = true;
          } else if (p.ea[i] > 0) {
            xl = std::max(xl, -k / p.ea[i]);
          } else {
            xr = std::min(xr, -k / p.ea[i]);
          }
        }
        if (empty) continue;
        const int x0 = static_cast<int>(std::ceil(xl)), x1 = static_cast<int>(std::floor(xr));
        if (x0 > x1) continue;
        if (y >= cy0 && y <= cy1) inside += std::max(0, std::min(x1, cx1) - std::max(x0, cx0) + 1);
        float* zrow = inv_depth.ptr<float>(y - sy);
        float* crow = color.ptr<float>(y - sy);
        int* irow = ids.ptr<int>(y - sy);
        double hx = Hi(0, 0) * x0 + Hi(0, 1) * y + Hi(0, 2);
        double hy = Hi(1, 0) * x0 + Hi(1, 1) * y + Hi(1, 2);
        double hw = Hi(2, 0) * x0 + Hi(2, 1) * y + Hi(2, 2);
        double iz = p.g[0] * x0 + p.g[1] * y + p.g[2];
        for (int x = x0; x <= x1;
             ++x, hx += Hi(0, 0), hy += Hi(1, 0), hw += Hi(2, 0), iz += p.g[0]) {
          const float izf = static_cast<float>(iz);
          if (izf <= zrow[x]) continue;
          zrow[x] = izf;
          irow[x] = p.face;
          const double inv = 1.0 / hw;
          sampleBilinear(f.lit, hx * inv, hy * inv, crow + 3 * x);
        }
      }
      r.inside_pixels[p.face] += inside;
    }
    for (int y = std::max(sy, cy0); y <= std::min(sy + rows - 1, cy1); ++y) {
      const int* irow = ids.ptr<int>(y - sy);
      for (int x = std::max(0, cx0); x <= std::min(W - 1, cx1); ++x)
        if (irow[x] >= 0) ++r.visible_pixels[irow[x]];
    }
    cv::Mat dst = r.image.rowRange(sy / ss, (sy + rows) / ss);
    if (ss == 1)
      color.rowRange(0, rows).copyTo(dst);
    else
      cv::resize(color.rowRange(0, rows), dst, dst.size(), 0, 0, cv::INTER_AREA);
  }
  return r;
}

}  // namespace rovis::sim::detail
