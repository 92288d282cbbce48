#include "segmentation/line_refinement.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace rovis::segmentation {
namespace {

float bilinearF(const cv::Mat& m, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= m.cols || y0 + 1 >= m.rows) return NAN;
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* r0 = m.ptr<float>(y0);
  const float* r1 = m.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

// Hesse form of a fitted line, theta in [0, pi).
Line fromPointDirection(const cv::Point2d& p, const cv::Point2d& d, int votes) {
  cv::Point2d n(-d.y, d.x);
  double theta = std::atan2(n.y, n.x);
  if (theta < 0) theta += CV_PI, n = -n;
  if (theta >= CV_PI) theta -= CV_PI, n = -n;
  Line l;
  l.theta = theta;
  l.rho = n.dot(p);
  l.votes = votes;
  return l;
}

// Total least squares line through points, reweighted three times with Huber weights (residuals
// beyond 1 px count linearly): texture pixels near a border do not pull it.
bool fitHuberLine(const std::vector<cv::Point2f>& pts, cv::Point2d* point, cv::Point2d* dir) {
  std::vector<double> w(pts.size(), 1.0);
  for (int it = 0; it < 4; ++it) {
    double sw = 0, mx = 0, my = 0;
    for (size_t i = 0; i < pts.size(); ++i) sw += w[i], mx += w[i] * pts[i].x, my += w[i] * pts[i].y;
    if (sw <= 0) return false;
    mx /= sw, my /= sw;
    double sxx = 0, syy = 0, sxy = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      const double dx = pts[i].x - mx, dy = pts[i].y - my;
      sxx += w[i] * dx * dx, syy += w[i] * dy * dy, sxy += w[i] * dx * dy;
    }
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);  // major axis
    *point = {mx, my};
    *dir = {std::cos(angle), std::sin(angle)};
    const cv::Point2d n(-dir->y, dir->x);
    for (size_t i = 0; i < pts.size(); ++i) {
      const double r = std::abs((pts[i].x - mx) * n.x + (pts[i].y - my) * n.y);
      w[i] = r <= 1.0 ? 1.0 : 1.0 / r;
    }
  }
  return true;
}

}  // namespace

void LineRefineOptions::check() const {
  if (!(band_px > 0 && band_px <= 5) || !(max_shift_px > 0) || min_points < 2)
    throw Error(ErrorCode::kBadArgument, "line refinement options out of range");
}

void refineLines(const Segmentation& s, double alignment_tol_deg, const LineRefineOptions& o,
                 std::vector<Line>* lines) {
  if (lines->empty()) return;
  const cv::Rect rect = s.roi.rect;
  cv::Mat fx, fy, mag;
  s.dx.convertTo(fx, CV_32F);
  s.dy.convertTo(fy, CV_32F);
  cv::magnitude(fx, fy, mag);
  const double cos_tol = std::cos(alignment_tol_deg * CV_PI / 180.0);
  const int reach = static_cast<int>(std::ceil(o.band_px));
  std::vector<cv::Point2f> pts;
  for (Line& l : *lines) {
    const double c = std::cos(l.theta), sn = std::sin(l.theta);
    const bool steep = std::abs(sn) < std::abs(c);
    const int first = steep ? rect.y : rect.x, n = steep ? rect.height : rect.width;
    pts.clear();
    for (int k = 0; k < n; ++k) {
      const int major = first + k;
      const double minor = steep ? (l.rho - major * sn) / c : (l.rho - major * c) / sn;
      const int mi = cvRound(minor);
      for (int d = -reach; d <= reach; ++d) {
        const int X = steep ? mi + d : major, Y = steep ? major : mi + d;
        const int x = X - rect.x, y = Y - rect.y;
        if (x < 1 || y < 1 || x + 1 >= rect.width || y + 1 >= rect.height) continue;
        if (!s.edges.at<uchar>(y, x)) continue;
        if (std::abs(X * c + Y * sn - l.rho) > o.band_px) continue;
        if (!aligned(s.dx.at<short>(y, x), s.dy.at<short>(y, x), c, sn, cos_tol)) continue;
        // Sub-pixel peak of the gradient magnitude along the line's normal.
        const float m0 = mag.at<float>(y, x);
        const float mm = bilinearF(mag, x - c, y - sn), mp = bilinearF(mag, x + c, y + sn);
        double off = 0;
        const double den = mm - 2.0 * m0 + mp;
        if (std::isfinite(den) && den < 0) off = std::clamp(0.5 * (mm - mp) / den, -1.0, 1.0);
        pts.emplace_back(static_cast<float>(X + off * c), static_cast<float>(Y + off * sn));
      }
    }
    if (static_cast<int>(pts.size()) < o.min_points) continue;
    cv::Point2d fp, fd;
    if (!fitHuberLine(pts, &fp, &fd)) continue;
    const Line r = fromPointDirection(fp, fd, l.votes);
    // Accept only a small correction: over the extent of its own edge pixels the refined line
    // stays within max_shift_px of the Hough line (the accumulator is off by up to half a cell
    // in rho and theta, which is a few pixels at the ends of a long line).
    const cv::Point2d dir = l.direction();
    double t_lo = 1e300, t_hi = -1e300;
    for (const auto& p : pts) {
      const double t = cv::Point2d(p).dot(dir);
      t_lo = std::min(t_lo, t);
      t_hi = std::max(t_hi, t);
    }
    const cv::Point2d foot = l.foot();
    double worst = 0;
    for (const double t : {t_lo, t_hi}) {
      const cv::Point2d on = foot + dir * (t - foot.dot(dir));
      worst = std::max(worst, std::abs(r.distance(on)));
    }
    if (worst <= o.max_shift_px) l = r;
  }
}

}  // namespace rovis::segmentation
