#include "features/corner_refinement.h"

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/sampling.h"

namespace rovis::features {
namespace {

struct FittedLine {
  cv::Point2d p, d;  // point and unit direction
  bool ok = false;
};

FittedLine fitSide(const cv::Mat& img, const cv::Point2d& a, const cv::Point2d& b,
                   const RefineOptions& o) {
  FittedLine out;
  const double len = cv::norm(b - a);
  if (len < 4) return out;
  const cv::Point2d d = (b - a) / len, n(-d.y, d.x);
  const double step = 0.25;  // across the edge
  const int m = static_cast<int>(std::ceil(o.search_px / step));
  std::vector<cv::Point2f> pts;
  std::vector<double> prof(2 * m + 1);
  // Polarity of this side: the sign of the mean cross-edge gradient decides which extremum to
  // follow, so that a parallel edge of opposite polarity nearby (a page edge) is not taken.
  // For colour images the side is measured in the channel where it has the most contrast.
  const double t0 = o.end_margin * len, t1 = (1 - o.end_margin) * len;
  double polarity = 0;
  int ch = 0;
  for (int c = 0; c < img.channels(); ++c) {
    double sum = 0;
    for (double t = t0; t <= t1; t += 4.0) {
      const cv::Point2d p = a + d * t;
      const double g = bilinear(img, c, p.x + n.x, p.y + n.y) - bilinear(img, c, p.x - n.x, p.y - n.y);
      if (std::isfinite(g)) sum += g;
    }
    if (std::abs(sum) > std::abs(polarity)) polarity = sum, ch = c;
  }
  const double sgn = polarity >= 0 ? 1.0 : -1.0;
  for (double t = t0; t <= t1; t += 1.0) {
    const cv::Point2d p = a + d * t;
    int best = -1;
    double best_g = 0;
    for (int k = -m; k <= m; ++k) {
      const cv::Point2d q = p + n * (k * step);
      const double g = sgn * (bilinear(img, ch, q.x + 0.5 * n.x, q.y + 0.5 * n.y) -
                              bilinear(img, ch, q.x - 0.5 * n.x, q.y - 0.5 * n.y));
      prof[k + m] = std::isfinite(g) ? g : -1e9;
      if (prof[k + m] > best_g) best_g = prof[k + m], best = k + m;
    }
    if (best < 0 || best_g < 2.0) continue;  // no edge here
    // Edge position: centroid of the derivative peak above 30 % of its height. A central
    // difference over bilinear samples is flat near the maximum, so a parabola through three
    // samples is biased by up to a quarter pixel; the centroid of the symmetric peak is not.
    const double floor_g = 0.3 * best_g;
    int lo = best, hi = best;
    while (lo > 0 && prof[lo - 1] > floor_g) --lo;
    while (hi < 2 * m && prof[hi + 1] > floor_g) ++hi;
    if (lo == 0 || hi == 2 * m) continue;  // peak cut by the window: another edge, or none
    double sw = 0, sx = 0;
    for (int k = lo; k <= hi; ++k) sw += prof[k] - floor_g, sx += (prof[k] - floor_g) * (k - m);
    const cv::Point2d e = p + n * (sx / sw * step);
    pts.emplace_back(static_cast<float>(e.x), static_cast<float>(e.y));
  }
  if (static_cast<int>(pts.size()) < o.min_points) return out;
  cv::Vec4f l;
  cv::fitLine(pts, l, cv::DIST_HUBER, 0, 1e-4, 1e-5);
  out.d = {l[0], l[1]};
  out.p = {l[2], l[3]};
  out.ok = true;
  return out;
}

bool intersect(const FittedLine& a, const FittedLine& b, cv::Point2d* x) {
  const double den = a.d.x * b.d.y - a.d.y * b.d.x;
  if (std::abs(den) < 1e-9) return false;
  const cv::Point2d w = b.p - a.p;
  const double t = (w.x * b.d.y - w.y * b.d.x) / den;
  *x = a.p + a.d * t;
  return true;
}

}  // namespace

void RefineOptions::check() const {
  if (!(search_px > 0 && search_px <= 20) || !(end_margin >= 0 && end_margin < 0.5) ||
      !(max_shift_px > 0) || min_points < 2)
    throw Error(ErrorCode::kBadArgument, "corner refinement options out of range");
}

Quad refineCorners(const cv::Mat& image, const cv::Point& offset, const Quad& corners,
                   const RefineOptions& o) {
  std::array<FittedLine, 4> sides;
  const cv::Point2d off(offset);
  for (int k = 0; k < 4; ++k) {
    sides[k] = fitSide(image, corners[k] - off, corners[(k + 1) % 4] - off, o);
    if (!sides[k].ok) {  // keep the Hough side
      const cv::Point2d a = corners[k] - off, b = corners[(k + 1) % 4] - off;
      sides[k].p = a;
      sides[k].d = (b - a) / cv::norm(b - a);
      sides[k].ok = true;
    }
  }
  Quad out = corners;
  for (int k = 0; k < 4; ++k) {
    cv::Point2d x;
    // Corner k lies on side k-1 (ending at it) and side k (starting at it).
    if (!intersect(sides[(k + 3) % 4], sides[k], &x)) continue;
    x += off;
    if (cv::norm(x - corners[k]) <= o.max_shift_px) out[k] = x;
  }
  return out;
}

}  // namespace rovis::features
