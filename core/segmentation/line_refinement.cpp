#include "segmentation/line_refinement.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace rovis::segmentation {
namespace {

// Gradient magnitude of the 3x3 Sobel derivatives at a pixel, and bilinearly between pixels;
// NaN outside.
float magnitudeAt(const cv::Mat& dx, const cv::Mat& dy, int x, int y) {
  const float gx = dx.at<short>(y, x), gy = dy.at<short>(y, x);
  return std::sqrt(gx * gx + gy * gy);
}
float bilinearMagnitude(const cv::Mat& dx, const cv::Mat& dy, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= dx.cols || y0 + 1 >= dx.rows) return NAN;
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  return (1 - fy) * ((1 - fx) * magnitudeAt(dx, dy, x0, y0) + fx * magnitudeAt(dx, dy, x0 + 1, y0)) +
         fy * ((1 - fx) * magnitudeAt(dx, dy, x0, y0 + 1) + fx * magnitudeAt(dx, dy, x0 + 1, y0 + 1));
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

namespace {

// The edge pixels of line l (full-image coordinates) whose gradient is across it, within the
// band, at sub-pixel gradient maxima along the normal, for the rows (steep lines) or columns from
// major_lo to major_hi.
void collect(const Segmentation& s, double cos_tol, const LineRefineOptions& o,
             const Line& l, double major_lo, double major_hi, std::vector<cv::Point2f>* pts) {
  const cv::Rect rect = s.roi.rect;
  const int reach = static_cast<int>(std::ceil(o.band_px));
  const double c = std::cos(l.theta), sn = std::sin(l.theta);
  const bool steep = std::abs(sn) < std::abs(c);
  const int first = steep ? rect.y : rect.x, n = steep ? rect.height : rect.width;
  const int k_lo = std::max(0, static_cast<int>(std::ceil(major_lo)) - first);
  const int k_hi = std::min(n - 1, static_cast<int>(std::floor(major_hi)) - first);
  pts->clear();
  for (int k = k_lo; k <= k_hi; ++k) {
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
      const float m0 = magnitudeAt(s.dx, s.dy, x, y);
      const float mm = bilinearMagnitude(s.dx, s.dy, x - c, y - sn);
      const float mp = bilinearMagnitude(s.dx, s.dy, x + c, y + sn);
      double off = 0;
      const double den = mm - 2.0 * m0 + mp;
      if (std::isfinite(den) && den < 0) off = std::clamp(0.5 * (mm - mp) / den, -1.0, 1.0);
      pts->emplace_back(static_cast<float>(X + off * c), static_cast<float>(Y + off * sn));
    }
  }
}

// The Huber line through pts, when it stays within max_shift_px of l over the extent of pts.
std::optional<Line> fitNear(const Line& l, const std::vector<cv::Point2f>& pts,
                            const LineRefineOptions& o) {
  if (static_cast<int>(pts.size()) < o.min_points) return std::nullopt;
  cv::Point2d fp, fd;
  if (!fitHuberLine(pts, &fp, &fd)) return std::nullopt;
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
  if (worst > o.max_shift_px) return std::nullopt;
  return r;
}

}  // namespace

void refineLines(const Segmentation& s, double alignment_tol_deg, const LineRefineOptions& o,
                 std::vector<Line>* lines) {
  if (lines->empty()) return;
  const double cos_tol = std::cos(alignment_tol_deg * CV_PI / 180.0);
  std::vector<cv::Point2f> pts;
  for (Line& l : *lines) {
    collect(s, cos_tol, o, l, -1e9, 1e9, &pts);
    if (const auto r = fitNear(l, pts, o)) l = *r;
  }
}

std::optional<Line> fitSide(const Segmentation& s, double alignment_tol_deg, const cv::Point2d& a,
                            const cv::Point2d& b, double end_fraction, const LineRefineOptions& o) {
  if (!(cv::norm(b - a) > 1e-9)) return std::nullopt;
  const Line line = fromPointDirection(a, (b - a) / cv::norm(b - a), 0);
  const double c = std::cos(line.theta), sn = std::sin(line.theta);
  const bool steep = std::abs(sn) < std::abs(c);
  const cv::Point2d p = a + end_fraction * (b - a), q = b + end_fraction * (a - b);
  const double ma = steep ? p.y : p.x, mb = steep ? q.y : q.x;
  std::vector<cv::Point2f> pts;
  collect(s, std::cos(alignment_tol_deg * CV_PI / 180.0), o, line,
          std::min(ma, mb), std::max(ma, mb), &pts);
  return fitNear(line, pts, o);
}

}  // namespace rovis::segmentation
