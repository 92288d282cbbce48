#include "roi/image_down.h"

#include <cmath>

namespace rovis::roi {

std::optional<ImageDown> ImageDown::fromDeskHomography(const cv::Matx33d& H, const cv::Size& image,
                                                      const cv::Point2d& desk_px) {
  if (image.width <= 0 || image.height <= 0) return std::nullopt;
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(H.val[i])) return std::nullopt;
  ImageDown out;
  out.c_ = cv::Point2d(0.5 * (image.width - 1), 0.5 * (image.height - 1));
  // The homography with the principal point moved to the origin: columns a, b (the plane's
  // axes) and c (its origin), each K [r1 r2 t] up to scale with K = diag(f, f, 1).
  const cv::Matx33d T(1, 0, -out.c_.x, 0, 1, -out.c_.y, 0, 0, 1);
  cv::Matx33d G = T * H;
  // A homography is known up to scale, sign included: the one under which the desk point seen
  // at desk_px lies in front of the camera (positive projective depth: G q = s (x, 1) with
  // s = 1 / q_3 for q = G^-1 (x, 1)).
  bool invertible = false;
  const cv::Matx33d Gi = G.inv(cv::DECOMP_LU, &invertible);
  if (!invertible) return std::nullopt;
  const cv::Vec3d q = Gi * cv::Vec3d(desk_px.x - out.c_.x, desk_px.y - out.c_.y, 1.0);
  if (!(std::abs(q[2]) > 0) || !std::isfinite(q[2])) return std::nullopt;
  if (q[2] < 0) G = -G;
  const cv::Vec3d a(G(0, 0), G(1, 0), G(2, 0)), b(G(0, 1), G(1, 1), G(2, 1)), c(G(0, 2), G(1, 2), G(2, 2));
  // r1 . r2 = 0 and |r1| = |r2|, linear in w = 1 / f^2: w A_i + B_i = 0, least squares.
  const double A1 = a[0] * b[0] + a[1] * b[1], B1 = a[2] * b[2];
  const double A2 = a[0] * a[0] + a[1] * a[1] - b[0] * b[0] - b[1] * b[1], B2 = a[2] * a[2] - b[2] * b[2];
  const double den = A1 * A1 + A2 * A2;
  const double w = den > 0 ? -(A1 * B1 + A2 * B2) / den : 0.0;
  const double width = static_cast<double>(image.width);
  out.f_ = width;
  if (w > 0 && std::isfinite(w)) {
    const double f = 1.0 / std::sqrt(w);
    if (f >= 0.2 * width && f <= 10.0 * width) out.f_ = f, out.f_implied_ = true;
  }
  const double f = out.f_;
  const cv::Vec3d r1(a[0] / f, a[1] / f, a[2]), r2(b[0] / f, b[1] / f, b[2]);
  const double n1 = cv::norm(r1), n2 = cv::norm(r2);
  if (!(n1 > 0) || !(n2 > 0)) return std::nullopt;
  cv::Vec3d n = (r1 / n1).cross(r2 / n2);
  const double nn = cv::norm(n);
  if (!(nn > 1e-9) || !std::isfinite(nn)) return std::nullopt;
  n /= nn;
  // The plane's origin in the camera frame (up to the same positive scale as r1): the camera
  // (at 0) lies on the side of the plane opposite to "down".
  const cv::Vec3d t(c[0] / f, c[1] / f, c[2]);
  const double side = n.dot(t / n1);
  if (!std::isfinite(side) || side == 0) return std::nullopt;
  out.d_ = side > 0 ? n : -n;
  return out;
}

cv::Point2d ImageDown::at(const cv::Point2d& px) const {
  if (!(f_ > 0)) return {0, 1};
  // The image of X + e d for a point X seen at normalised p: (d_xy - p d_z) / X_z to first
  // order in e.
  const cv::Point2d p = (px - c_) / f_;
  const cv::Point2d u(d_[0] - p.x * d_[2], d_[1] - p.y * d_[2]);
  const double l = cv::norm(u);
  return l > 1e-9 ? u / l : cv::Point2d(0, 0);
}

}  // namespace rovis::roi
