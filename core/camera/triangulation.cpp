#include "camera/triangulation.h"

#include <cmath>
#include <cstdint>

#include <Eigen/SVD>

namespace rovis::camera {
namespace {

// Each view contributes two rows of p x (P X) = 0:  x * P.row(2) - P.row(0),  y * P.row(2) - P.row(1).
// Rows are normalised so that neither view dominates through its scale.
void addRows(Eigen::Matrix4d& A, int r, const cv::Matx34d& P, const cv::Point2d& x) {
  for (int k = 0; k < 2; ++k) {
    const double coord = k == 0 ? x.x : x.y;
    Eigen::RowVector4d row;
    for (int j = 0; j < 4; ++j) row(j) = coord * P(2, j) - P(k, j);
    const double n = row.norm();
    A.row(r + k) = n > 0 ? (row / n).eval() : row;
  }
}

}  // namespace

double depth(const cv::Matx34d& P, const cv::Vec3d& X) {
  const cv::Vec3d x = P * cv::Vec4d(X[0], X[1], X[2], 1.0);
  const cv::Matx33d M = P.get_minor<3, 3>(0, 0);
  const double det = cv::determinant(M);
  const double m3 = std::sqrt(M(2, 0) * M(2, 0) + M(2, 1) * M(2, 1) + M(2, 2) * M(2, 2));
  // Hartley & Zisserman Eq. 6.15: depth = sign(det M) w / (T ||m3||), with T = 1 here.
  return (det > 0 ? 1.0 : -1.0) * x[2] / m3;
}

Triangulated triangulate(const cv::Matx34d& P_L, const cv::Matx34d& P_R, const cv::Point2d& x_L,
                         const cv::Point2d& x_R) {
  Eigen::Matrix4d A;
  addRows(A, 0, P_L, x_L);
  addRows(A, 2, P_R, x_R);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  Triangulated t;
  if (std::abs(h(3)) < 1e-15) {  // point at infinity: parallel rays
    t.X = cv::Vec3d(NAN, NAN, NAN);
    t.reprojection_px = INFINITY;
    t.in_front = false;
    return t;
  }
  t.X = cv::Vec3d(h(0) / h(3), h(1) / h(3), h(2) / h(3));
  double ss = 0;
  for (int v = 0; v < 2; ++v) {
    const cv::Matx34d& P = v == 0 ? P_L : P_R;
    const cv::Point2d& x = v == 0 ? x_L : x_R;
    const cv::Vec3d p = P * cv::Vec4d(t.X[0], t.X[1], t.X[2], 1.0);
    const double dx = p[0] / p[2] - x.x, dy = p[1] / p[2] - x.y;
    ss += dx * dx + dy * dy;
  }
  t.reprojection_px = std::sqrt(ss / 2.0);
  t.in_front = depth(P_L, t.X) > 0 && depth(P_R, t.X) > 0;
  return t;
}

size_t TriangulationCache::Hash::operator()(const Key& k) const {
  uint64_t h = 1469598103934665603ull;  // FNV-1a over the key's bytes
  const auto* b = reinterpret_cast<const unsigned char*>(k.v);
  for (size_t i = 0; i < sizeof k.v; ++i) h = (h ^ b[i]) * 1099511628211ull;
  return static_cast<size_t>(h);
}

const Triangulated& TriangulationCache::operator()(const cv::Point2d& x_L, const cv::Point2d& x_R) {
  const Key k{{x_L.x, x_L.y, x_R.x, x_R.y}};
  auto it = done_.find(k);
  if (it == done_.end()) it = done_.emplace(k, triangulate(P_L_, P_R_, x_L, x_R)).first;
  return it->second;
}

}  // namespace rovis::camera
