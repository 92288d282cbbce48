#include "common/object_frame.h"

#include <algorithm>
#include <cmath>

namespace rovis {
namespace {

cv::Vec3d closestMidpoint(const cv::Vec3d& p1, const cv::Vec3d& p3, const cv::Vec3d& p2,
                          const cv::Vec3d& p4) {
  const cv::Vec3d u = p3 - p1, v = p4 - p2, w = p1 - p2;
  const double a = u.dot(u), b = u.dot(v), c = v.dot(v), d = u.dot(w), e = v.dot(w);
  const double den = a * c - b * b;
  if (std::abs(den) < 1e-18) return (p1 + p2 + p3 + p4) * 0.25;
  const double s = (b * e - c * d) / den;
  const double t = (a * e - b * d) / den;
  return ((p1 + u * s) + (p2 + v * t)) * 0.5;
}

}  // namespace

ObjectFrame objectFrame(const Corners3& P) {
  ObjectFrame f;
  f.origin = closestMidpoint(P[0], P[2], P[1], P[3]);
  // Average the two parallel sides for each axis: less sensitive to one noisy corner.
  const cv::Vec3d xs = (P[2] - P[1]) + (P[3] - P[0]);
  const cv::Vec3d ys = (P[1] - P[0]) + (P[2] - P[3]);
  f.height_m = 0.5 * (cv::norm(P[2] - P[1]) + cv::norm(P[3] - P[0]));
  f.width_m = 0.5 * (cv::norm(P[1] - P[0]) + cv::norm(P[2] - P[3]));
  // The top's normal from both pairs; x parallel to P2P3 as the paper defines it, but its
  // direction in the top taken from all four sides: y's pair turned by -90 degrees about the
  // normal points along x too, and the sum of the two weighs each pair by its length, as a
  // side's direction is the better known the longer it is (one corner a pixel off turns a short
  // side several times more than a long one). For a rectangle the frame is the same.
  const cv::Vec3d zs = xs.cross(ys);
  cv::Vec3d x, y, z;
  if (cv::norm(zs) > 1e-12 * std::max(1e-300, cv::norm(xs) * cv::norm(ys))) {
    z = cv::normalize(zs);
    cv::Vec3d xc = xs + ys.cross(z);
    xc -= z * z.dot(xc);
    x = cv::normalize(xc);
    y = z.cross(x);
  } else {  // degenerate (collinear corners): the sides as they are
    x = cv::normalize(xs);
    y = cv::normalize(ys - x * ys.dot(x));
    z = x.cross(y);
  }
  f.R = cv::Matx33d(x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]);
  const double r20 = std::clamp(f.R(2, 0), -1.0, 1.0);
  f.theta_deg = -std::asin(r20) * 180.0 / CV_PI;
  f.psi_deg = std::atan2(f.R(1, 0), f.R(0, 0)) * 180.0 / CV_PI;
  f.phi_deg = std::atan2(f.R(2, 1), f.R(2, 2)) * 180.0 / CV_PI;
  return f;
}

double angleDifferenceDeg(double a, double b, double period) {
  double d = std::fmod(a - b, period);
  if (d < 0) d += period;
  return std::min(d, period - d);
}

}  // namespace rovis
