#include "common/quad.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace rovis {

double signedArea(const Quad& q) {
  double s = 0.0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d& a = q[i];
    const cv::Point2d& b = q[(i + 1) % 4];
    s += a.x * b.y - b.x * a.y;
  }
  return 0.5 * s;  // with y down, clockwise on screen gives a positive value
}

namespace {

template <class Points>
bool insideConvexPolygon(const Points& q, const cv::Point2d& p, double margin) {
  const size_t n = q.size();
  double area2 = 0;
  for (size_t i = 0; i < n; ++i) area2 += q[i].x * q[(i + 1) % n].y - q[(i + 1) % n].x * q[i].y;
  const double sgn = area2 >= 0 ? 1.0 : -1.0;
  for (size_t k = 0; k < n; ++k) {
    const cv::Point2d e = q[(k + 1) % n] - q[k], r = p - q[k];
    const double len = cv::norm(e);
    if (len <= 0 || sgn * (e.x * r.y - e.y * r.x) / len < -margin) return false;
  }
  return n >= 3;
}

}  // namespace

bool insideQuad(const Quad& q, const cv::Point2d& p, double margin) {
  return insideConvexPolygon(q, p, margin);
}

bool insideConvex(const std::vector<cv::Point2d>& polygon, const cv::Point2d& p, double margin) {
  return insideConvexPolygon(polygon, p, margin);
}

bool quadInside(const Quad& inner, const Quad& outer, double margin) {
  for (const auto& p : inner)
    if (!insideQuad(outer, p, margin)) return false;
  return true;
}

bool isConvex(const Quad& q) {
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d d1 = q[(i + 1) % 4] - q[i];
    const cv::Point2d d2 = q[(i + 2) % 4] - q[(i + 1) % 4];
    const double c = d1.x * d2.y - d1.y * d2.x;
    if (std::abs(c) < 1e-12) return false;
    const int s = c > 0 ? 1 : -1;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

Quad orderTopLeftClockwise(const Quad& corners) {
  cv::Point2d c(0, 0);
  for (const auto& p : corners) c += p * 0.25;
  Quad q = corners;
  // Clockwise on screen (y down) is increasing atan2(y, x).
  std::sort(q.begin(), q.end(), [&](const cv::Point2d& a, const cv::Point2d& b) {
    return std::atan2(a.y - c.y, a.x - c.x) < std::atan2(b.y - c.y, b.x - c.x);
  });
  const int s = topLeftShift(q);
  Quad out;
  for (int i = 0; i < 4; ++i) out[i] = q[(i + s) % 4];
  return out;
}

int topLeftShift(const Quad& q) {
  int best = 0;
  for (int i = 1; i < 4; ++i) {
    const double si = q[i].x + q[i].y, sb = q[best].x + q[best].y;
    if (si < sb - 1e-9 || (std::abs(si - sb) <= 1e-9 && q[i].y < q[best].y)) best = i;
  }
  return best;
}

cv::Point2d outwardNormal(const Quad& q, int k) {
  const cv::Point2d a = q[k], b = q[(k + 1) % 4];
  const double len = std::max(1e-9, cv::norm(b - a));
  cv::Point2d n(-(b.y - a.y) / len, (b.x - a.x) / len);
  if (n.dot((a + b) * 0.5 - cornerMean(q)) < 0) n = -n;
  return n;
}

double extentAcross(const Quad& q, int k) {
  return std::abs((0.5 * (q[(k + 2) % 4] + q[(k + 3) % 4]) - 0.5 * (q[k] + q[(k + 1) % 4]))
                      .dot(outwardNormal(q, k)));
}

cv::Point2d diagonalIntersection(const Quad& q) {
  const cv::Point2d p = q[0], r = q[2] - q[0];
  const cv::Point2d s0 = q[1], s = q[3] - q[1];
  const double den = r.x * s.y - r.y * s.x;
  if (std::abs(den) < 1e-12) return (q[0] + q[1] + q[2] + q[3]) * 0.25;
  const double t = ((s0.x - p.x) * s.y - (s0.y - p.y) * s.x) / den;
  return p + r * t;
}

double overlapFraction(const Quad& inner, const Quad& outer) {
  std::vector<cv::Point2f> a, b, out;
  for (const auto& p : inner) a.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  for (const auto& p : outer) b.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  const double ai = area(inner);
  if (ai <= 0) return 0.0;
  const float inter = cv::intersectConvexConvex(a, b, out, true);
  return std::clamp(static_cast<double>(inter) / ai, 0.0, 1.0);
}

double smallerOverlap(const Quad& a, const Quad& b) {
  return area(a) < area(b) ? overlapFraction(a, b) : overlapFraction(b, a);
}

double maxCornerDistance(const Quad& a, const Quad& b, int* best_shift) {
  double best = 1e300;
  int bs = 0;
  for (int s = 0; s < 4; ++s) {
    double m = 0;
    for (int i = 0; i < 4; ++i) m = std::max(m, cv::norm(a[i] - b[(i + s) % 4]));
    if (m < best) best = m, bs = s;
  }
  if (best_shift) *best_shift = bs;
  return best;
}

cv::Vec3d lineThrough(const cv::Point2d& a, const cv::Point2d& b) {
  return cv::Vec3d(a.x, a.y, 1).cross(cv::Vec3d(b.x, b.y, 1));
}

bool meetLines(const cv::Vec3d& l1, const cv::Vec3d& l2, cv::Point2d* p) {
  const cv::Vec3d h = l1.cross(l2);
  if (std::abs(h[2]) < 1e-12) return false;
  *p = {h[0] / h[2], h[1] / h[2]};
  return true;
}

bool replaceSide(const Quad& q, int k, const cv::Vec3d& line, Quad* out) {
  Quad r = q;
  if (!meetLines(line, lineThrough(q[(k + 3) % 4], q[k]), &r[k]) ||
      !meetLines(line, lineThrough(q[(k + 1) % 4], q[(k + 2) % 4]), &r[(k + 1) % 4]))
    return false;
  *out = r;
  return true;
}

}  // namespace rovis
