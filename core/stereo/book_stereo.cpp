#include "stereo/book_stereo.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "camera/triangulation.h"
#include "common/error.h"

namespace rovis::stereo {

void StereoOptions::check() const {
  if (!(max_epipolar_px > 0) || !(max_reprojection_px > 0) || !(min_ncc >= -1 && min_ncc <= 1) ||
      !(max_corner_angle_error_deg > 0) || !(max_nonplanarity > 0) || !(min_side_m > 0) ||
      !(max_side_m > min_side_m))
    throw Error(ErrorCode::kBadArgument, "stereo options out of range");
}

std::optional<cv::Vec3d> backProject(const cv::Matx34d& P, const cv::Point2d& x, const Plane& plane) {
  return RayCaster(P).onPlane(x, plane);
}

RayCaster::RayCaster(const cv::Matx34d& P)
    : C_(camera::StereoCalibration::cameraCentre(P)), M_inv_(P.get_minor<3, 3>(0, 0).inv()) {}

std::optional<cv::Vec3d> RayCaster::onPlane(const cv::Point2d& x, const Plane& plane) const {
  const cv::Vec3d dir = M_inv_ * cv::Vec3d(x.x, x.y, 1.0);
  const double den = plane.n.dot(dir);
  if (std::abs(den) < 1e-12) return std::nullopt;
  return C_ + dir * ((plane.d - plane.n.dot(C_)) / den);
}

std::optional<Plane> fitPlane(const std::vector<cv::Vec3d>& pts, const cv::Vec3d& viewpoint) {
  if (pts.size() < 3) return std::nullopt;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += Eigen::Vector3d(p[0], p[1], p[2]);
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d q = Eigen::Vector3d(p[0], p[1], p[2]) - c;
    S += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  if (es.eigenvalues()(1) < 1e-12) return std::nullopt;  // collinear
  const Eigen::Vector3d n = es.eigenvectors().col(0);
  Plane pl;
  pl.n = cv::Vec3d(n(0), n(1), n(2));
  pl.d = pl.n.dot(cv::Vec3d(c(0), c(1), c(2)));
  if (pl.signedDistance(viewpoint) < 0) pl.n = -pl.n, pl.d = -pl.d;
  return pl;
}

double epipolarDistance(const cv::Matx33d& F, const cv::Point2d& xl, const cv::Point2d& xr) {
  const cv::Vec3d l(xl.x, xl.y, 1.0), r(xr.x, xr.y, 1.0);
  const cv::Vec3d lr = F * l;          // line in the right image
  const cv::Vec3d ll = F.t() * r;      // line in the left image
  const double e = r.dot(lr);
  const double dr = std::abs(e) / std::max(1e-12, std::hypot(lr[0], lr[1]));
  const double dl = std::abs(e) / std::max(1e-12, std::hypot(ll[0], ll[1]));
  return 0.5 * (dr + dl);
}

namespace {

EpipolarQuad makeEpipolar(const cv::Matx33d& G, const Quad& q) {
  EpipolarQuad e;
  e.corners = q;
  for (int i = 0; i < 4; ++i) {
    cv::Vec3d l = G * cv::Vec3d(q[i].x, q[i].y, 1.0);
    const double n = std::hypot(l[0], l[1]);
    e.lines[i] = n > 1e-12 ? l / n : cv::Vec3d(0, 0, 1e12);
  }
  return e;
}

}  // namespace

EpipolarQuad EpipolarQuad::left(const cv::Matx33d& F, const Quad& q) { return makeEpipolar(F, q); }
EpipolarQuad EpipolarQuad::right(const cv::Matx33d& F, const Quad& q) {
  return makeEpipolar(F.t(), q);
}

double bestShift(const EpipolarQuad& L, const EpipolarQuad& R, int* shift) {
  double d[4][4];  // d[i][j]: left corner i against right corner j
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const cv::Vec3d& lr = L.lines[i];  // in the right image
      const cv::Vec3d& ll = R.lines[j];  // in the left image
      d[i][j] = 0.5 * (std::abs(lr[0] * R.corners[j].x + lr[1] * R.corners[j].y + lr[2]) +
                       std::abs(ll[0] * L.corners[i].x + ll[1] * L.corners[i].y + ll[2]));
    }
  double best = 1e300;
  for (int s = 0; s < 4; ++s) {
    const double sum = d[0][s] + d[1][(1 + s) % 4] + d[2][(2 + s) % 4] + d[3][(3 + s) % 4];
    if (sum < best) best = sum, *shift = s;
  }
  return best / 4.0;
}

double bestShift(const cv::Matx33d& F, const Quad& left, const Quad& right, int* shift) {
  return bestShift(EpipolarQuad::left(F, left), EpipolarQuad::right(F, right), shift);
}

std::vector<double> sampleQuad(const cv::Mat& img, const Quad& q, int n) {
  std::vector<cv::Point2f> src = {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, dst;
  for (const auto& p : q) dst.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  const cv::Matx33d H(cv::getPerspectiveTransform(src, dst));
  std::vector<double> out(static_cast<size_t>(n) * n, std::numeric_limits<double>::quiet_NaN());
  // The grid reaches 4 % beyond the outline so that the borders themselves are compared: a right
  // outline shifted along the epipolar lines (a neighbouring text column, a similar book) then
  // misaligns them.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = -0.04 + 1.08 * (j + 0.5) / n, v = -0.04 + 1.08 * (i + 0.5) / n;
      const cv::Vec3d h = H * cv::Vec3d(u, v, 1.0);
      const double x = h[0] / h[2], y = h[1] / h[2];
      const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
      if (x0 < 0 || y0 < 0 || x0 + 1 >= img.cols || y0 + 1 >= img.rows) continue;
      const double fx = x - x0, fy = y - y0;
      const uchar* r0 = img.ptr<uchar>(y0);
      const uchar* r1 = img.ptr<uchar>(y0 + 1);
      out[static_cast<size_t>(i) * n + j] =
          (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
    }
  return out;
}

double sampledNcc(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t m = std::min(a.size(), b.size());
  double ma = 0, mb = 0;
  size_t count = 0;
  for (size_t i = 0; i < m; ++i)
    if (a[i] == a[i] && b[i] == b[i]) ma += a[i], mb += b[i], ++count;
  if (count < 16) return -1.0;
  ma /= count, mb /= count;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < m; ++i) {
    if (!(a[i] == a[i] && b[i] == b[i])) continue;
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  // A flat cover (no texture) correlates with anything of similar brightness: score it by the
  // brightness agreement instead of a noisy correlation.
  const double flat = 4.0 * 4.0 * count;
  if (saa < flat || sbb < flat) return 1.0 - std::min(1.0, std::abs(ma - mb) / 32.0);
  return sab / std::sqrt(saa * sbb);
}

double quadNcc(const cv::Mat& a_img, const Quad& a, const cv::Mat& b_img, const Quad& b, int n) {
  return sampledNcc(sampleQuad(a_img, a, n), sampleQuad(b_img, b, n));
}

std::optional<StereoBook> triangulateBook(const camera::StereoCalibration& calib,
                                          const cv::Matx33d& F, const Quad& il, const Quad& ir,
                                          const StereoOptions& o, camera::TriangulationCache* cache) {
  StereoBook b;
  b.left = il;
  b.right = ir;
  double ep = 0, rep = 0;
  for (int i = 0; i < 4; ++i) {
    ep += epipolarDistance(F, il[i], ir[i]);
    const camera::Triangulated t =
        cache ? (*cache)(il[i], ir[i]) : camera::triangulate(calib.P_L, calib.P_R, il[i], ir[i]);
    if (!t.in_front || !std::isfinite(t.X[0])) return std::nullopt;
    b.corners_world[i] = t.X;
    rep += t.reprojection_px * t.reprojection_px;
  }
  b.epipolar_px = ep / 4;
  b.reprojection_px = std::sqrt(rep / 4);
  if (b.epipolar_px > o.max_epipolar_px || b.reprojection_px > o.max_reprojection_px)
    return std::nullopt;
  const Corners3& P = b.corners_world;
  double worst = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Vec3d u = P[(i + 1) % 4] - P[i], v = P[(i + 3) % 4] - P[i];
    const double nu = cv::norm(u), nv = cv::norm(v);
    if (nu < o.min_side_m || nu > o.max_side_m) return std::nullopt;
    const double ang = std::acos(std::clamp(u.dot(v) / (nu * nv), -1.0, 1.0)) * 180.0 / CV_PI;
    worst = std::max(worst, std::abs(ang - 90.0));
  }
  b.corner_angle_error_deg = worst;
  if (worst > o.max_corner_angle_error_deg) return std::nullopt;
  // Non-planarity: the two diagonals of a planar quad intersect.
  {
    const cv::Vec3d u = P[2] - P[0], v = P[3] - P[1], w = P[0] - P[1];
    const cv::Vec3d nrm = u.cross(v);
    const double nn = cv::norm(nrm);
    const double gap = nn > 1e-12 ? std::abs(w.dot(nrm)) / nn : 0.0;
    b.nonplanarity = gap / (0.5 * (cv::norm(u) + cv::norm(v)));
  }
  if (b.nonplanarity > o.max_nonplanarity) return std::nullopt;
  return b;
}

std::optional<StereoBook> reconstructBook(const camera::StereoCalibration& calib,
                                          const cv::Matx33d& F, const Quad& il, const Quad& ir,
                                          const cv::Mat& grey_L, const cv::Mat& grey_R,
                                          const Quad& image_left, const Quad& image_right,
                                          const StereoOptions& o) {
  auto b = triangulateBook(calib, F, il, ir, o);
  if (!b) return std::nullopt;
  b->ncc = quadNcc(grey_L, image_left, grey_R, image_right, kCoverGrid);
  if (b->ncc < o.min_ncc) return std::nullopt;
  b->frame = objectFrame(b->corners_world);
  return b;
}

}  // namespace rovis::stereo
