#include "stereo/cover_plane.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "camera/triangulation.h"
#include "common/error.h"
#include "common/sampling.h"
#include "stereo/book_stereo.h"

namespace rovis::stereo {

void CoverPlaneOptions::check() const {
  if (grid < 4 || grid > 256 || !(inset >= 0 && inset < 0.45) || !(scan_px >= 0) ||
      !(scan_step_px > 0) || !(final_step_px > 0) || max_evaluations < 1 ||
      !(max_shift_px > 0) || !(min_contrast >= 0) || !(hidden_margin_px >= 0) || !(smoothing_sigma_px >= 0 && smoothing_sigma_px <= 5) ||
      !(min_visible > 0 && min_visible <= 1) || !std::isfinite(min_gain))
    throw Error(ErrorCode::kBadArgument, "cover plane options out of range");
}

namespace {

// An n x n grid over the quad's interior through the homography from the unit square, the
// fraction `inset` left out at each border (sample centres, row by row).
std::vector<cv::Point2d> interiorGrid(const Quad& q, int n, double inset) {
  std::vector<cv::Point2f> unit = {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, corners;
  for (const auto& p : q) corners.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  const cv::Matx33d H(cv::getPerspectiveTransform(unit, corners));
  std::vector<cv::Point2d> grid;
  grid.reserve(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = inset + (1 - 2 * inset) * (j + 0.5) / n;
      const double v = inset + (1 - 2 * inset) * (i + 0.5) / n;
      const cv::Vec3d x = H * cv::Vec3d(u, v, 1.0);
      grid.emplace_back(x[0] / x[2], x[1] / x[2]);
    }
  return grid;
}

using Params = std::array<double, 3>;

// Bounding box of points (at least one).
cv::Rect2d bounds(const std::vector<cv::Point2d>& pts) {
  double x0 = pts[0].x, y0 = pts[0].y, x1 = x0, y1 = y0;
  for (const auto& p : pts) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  return {x0, y0, x1 - x0, y1 - y0};
}

// The right lens's distortion (ideal -> delivered pixels) over a rectangle, from a grid of exact
// values every `step` pixels and bilinear interpolation in between: distortion is smooth, and
// distorting every sample at every evaluation cost about 4 ms per book (150 evaluations of 900
// samples through cv::projectPoints, k1 = -0.15). Identity without a lens.
class DistortionGrid {
 public:
  DistortionGrid(const camera::StereoCalibration& calib, const std::vector<cv::Point2d>& ideal,
                 double margin, double step = 8.0)
      : step_(step) {
    if (!calib.distortsRight() || ideal.empty()) return;
    const cv::Rect2d b = bounds(ideal);
    origin_ = {b.x - margin, b.y - margin};
    cols_ = static_cast<int>(std::ceil((b.width + 2 * margin) / step)) + 2;
    rows_ = static_cast<int>(std::ceil((b.height + 2 * margin) / step)) + 2;
    std::vector<cv::Point2d> nodes;
    for (int r = 0; r < rows_; ++r)
      for (int c = 0; c < cols_; ++c) nodes.emplace_back(origin_.x + c * step, origin_.y + r * step);
    delivered_ = calib.distortRight(nodes);
  }
  cv::Point2d operator()(const cv::Point2d& p) const {
    if (delivered_.empty()) return p;
    const double u = std::clamp((p.x - origin_.x) / step_, 0.0, cols_ - 1.000001);
    const double v = std::clamp((p.y - origin_.y) / step_, 0.0, rows_ - 1.000001);
    const int c = static_cast<int>(u), r = static_cast<int>(v);
    const double fu = u - c, fv = v - r;
    auto at = [&](int rr, int cc) { return delivered_[static_cast<size_t>(rr) * cols_ + cc]; };
    return (1 - fv) * ((1 - fu) * at(r, c) + fu * at(r, c + 1)) +
           fv * ((1 - fu) * at(r + 1, c) + fu * at(r + 1, c + 1));
  }

 private:
  double step_;
  cv::Point2d origin_;
  int cols_ = 0, rows_ = 0;
  std::vector<cv::Point2d> delivered_;
};

// A smoothed cut-out of an image, sampled in the image's coordinates. Sharp edges lock a
// correlation's optimum towards whole pixels under bilinear interpolation; a little blur
// removes that bias.
struct Patch {
  cv::Mat img;
  cv::Point offset;
  Patch(const cv::Mat& grey, const std::vector<cv::Point2d>& pts, double margin, double sigma) {
    const cv::Rect2d b = bounds(pts);
    const double pad = margin + 3 * sigma + 2;
    cv::Rect r(cv::Point(static_cast<int>(std::floor(b.x - pad)), static_cast<int>(std::floor(b.y - pad))),
               cv::Point(static_cast<int>(std::ceil(b.br().x + pad)), static_cast<int>(std::ceil(b.br().y + pad))));
    r &= cv::Rect(0, 0, grey.cols, grey.rows);
    offset = r.tl();
    if (r.empty()) return;
    if (sigma > 0)
      cv::GaussianBlur(grey(r), img, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
    else
      img = grey(r);
  }
  double at(const cv::Point2d& p) const {
    return img.empty() ? NAN : bilinear(img, 0, p.x - offset.x, p.y - offset.y);
  }
};

// The cover's samples and the plane's parametrisation.
class CoverFit {
 public:
  CoverFit(const camera::StereoCalibration& calib, const Patch& grey_R,
           const DistortionGrid& distort_R, const Quad& il, const std::array<cv::Vec3d, 3>& X0,
           const cv::Vec3d& C_L)
      : calib_(calib), grey_R_(grey_R), distort_R_(distort_R), il_(il), C_L_(C_L) {
    for (int i = 0; i < 3; ++i) {
      ray_[i] = X0[i] - C_L;
      // Right pixels per unit of ray parameter at the corner: a displacement of one pixel
      // along the epipolar line is 1 / rate of it.
      const cv::Point2d a = camera::StereoCalibration::project(calib.P_R, C_L + ray_[i]);
      const cv::Point2d b = camera::StereoCalibration::project(calib.P_R, C_L + 1.001 * ray_[i]);
      per_px_[i] = 0.001 / std::max(1e-9, cv::norm(b - a));
    }
  }

  // Ideal right corners of the plane with parameters p; false when it is degenerate.
  bool rightCorners(const Params& p, Quad* ir) const {
    std::array<cv::Vec3d, 3> X;
    for (int i = 0; i < 3; ++i) X[i] = C_L_ + (1.0 + p[i] * per_px_[i]) * ray_[i];
    Plane pl;
    pl.n = (X[1] - X[0]).cross(X[2] - X[0]);
    const double nn = cv::norm(pl.n);
    if (!(nn > 1e-12)) return false;
    pl.n /= nn;
    pl.d = pl.n.dot(X[0]);
    const auto X3 = backProject(calib_.P_L, il_[3], pl);
    if (!X3) return false;
    for (int i = 0; i < 3; ++i) (*ir)[i] = camera::StereoCalibration::project(calib_.P_R, X[i]);
    (*ir)[3] = camera::StereoCalibration::project(calib_.P_R, *X3);
    return true;
  }

  void setLeftSamples(std::vector<cv::Point2d> ideal, std::vector<double> grey) {
    ideal_L_ = std::move(ideal);
    grey_L_ = std::move(grey);
  }

  // Correlation of the left samples with the right image through the plane with parameters p.
  double score(const Params& p) {
    ++evaluations;
    Quad ir;
    if (!rightCorners(p, &ir)) return -2.0;
    std::vector<cv::Point2f> src, dst;
    for (int i = 0; i < 4; ++i) {
      src.emplace_back(static_cast<float>(il_[i].x), static_cast<float>(il_[i].y));
      dst.emplace_back(static_cast<float>(ir[i].x), static_cast<float>(ir[i].y));
    }
    const cv::Matx33d H(cv::getPerspectiveTransform(src, dst));
    std::vector<cv::Point2d> pr(ideal_L_.size());
    for (size_t k = 0; k < ideal_L_.size(); ++k) {
      const cv::Vec3d h = H * cv::Vec3d(ideal_L_[k].x, ideal_L_[k].y, 1.0);
      pr[k] = {h[0] / h[2], h[1] / h[2]};
    }
    for (auto& p : pr) p = distort_R_(p);
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    int n = 0;
    for (size_t k = 0; k < pr.size(); ++k) {
      const double b = grey_R_.at(pr[k]);
      if (!std::isfinite(b)) continue;
      const double a = grey_L_[k];
      sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
      ++n;
    }
    if (n < static_cast<int>(pr.size()) / 2) return -2.0;  // mostly outside the right image
    const double va = saa - sa * sa / n, vb = sbb - sb * sb / n, cab = sab - sa * sb / n;
    if (!(va > 0) || !(vb > 0)) return -2.0;
    return cab / std::sqrt(va * vb);
  }

  int evaluations = 0;

 private:
  const camera::StereoCalibration& calib_;
  const Patch& grey_R_;
  const DistortionGrid& distort_R_;
  Quad il_;
  cv::Vec3d C_L_;
  std::array<cv::Vec3d, 3> ray_;
  std::array<double, 3> per_px_;
  std::vector<cv::Point2d> ideal_L_;
  std::vector<double> grey_L_;
};

}  // namespace

std::optional<CoverPlane> refineCoverPlane(const camera::StereoCalibration& calib,
                                           const cv::Mat& grey_L, const cv::Mat& grey_R,
                                           const Quad& il, const Quad& ir,
                                           const CoverPlaneOptions& o,
                                           const std::vector<std::vector<cv::Point2d>>& hidden_left) {
  o.check();
  if (grey_L.type() != CV_8UC1 || grey_R.type() != CV_8UC1)
    throw Error(ErrorCode::kBadArgument, "refineCoverPlane needs 8-bit grey images");
  // The corners' own plane, and their points on it along the left rays.
  std::vector<cv::Vec3d> X;
  for (int i = 0; i < 4; ++i) {
    const camera::Triangulated t = camera::triangulate(calib.P_L, calib.P_R, il[i], ir[i]);
    if (!t.in_front || !std::isfinite(t.X[0])) return std::nullopt;
    X.push_back(t.X);
  }
  const cv::Vec3d C_L = camera::StereoCalibration::cameraCentre(calib.P_L);
  const auto plane0 = fitPlane(X, C_L);
  if (!plane0) return std::nullopt;
  std::array<cv::Vec3d, 3> X0;
  for (int i = 0; i < 3; ++i) {
    const auto p = backProject(calib.P_L, il[i], *plane0);
    if (!p) return std::nullopt;
    X0[i] = *p;
  }
  std::vector<cv::Point2d> corners_R(ir.begin(), ir.end());
  const Patch patch_R(grey_R, calib.distortRight(corners_R), o.max_shift_px + o.scan_px,
                      o.smoothing_sigma_px);
  const DistortionGrid distort_R(calib, corners_R, o.max_shift_px + o.scan_px + 8.0);
  CoverFit fit(calib, patch_R, distort_R, il, X0, C_L);

  // The cover's interior on a grid, in the left view.
  const std::vector<cv::Point2d> ideal = interiorGrid(il, o.grid, o.inset);
  const std::vector<cv::Point2d> delivered = calib.distortLeft(ideal);
  const Patch patch_L(grey_L, delivered, 1.0, o.smoothing_sigma_px);
  std::vector<cv::Point2d> kept;
  std::vector<double> grey;
  double s = 0, ss = 0;
  for (size_t k = 0; k < ideal.size(); ++k) {
    bool hidden = false;
    for (const auto& poly : hidden_left)
      hidden = hidden || insideConvex(poly, delivered[k], o.hidden_margin_px);
    if (hidden) continue;
    const double g = patch_L.at(delivered[k]);
    if (!std::isfinite(g)) continue;
    kept.push_back(ideal[k]);
    grey.push_back(g);
    s += g, ss += g * g;
  }
  const size_t n = kept.size();
  if (n < o.min_visible * ideal.size()) return std::nullopt;
  const double sd = std::sqrt(std::max(0.0, ss / n - (s / n) * (s / n)));
  if (sd < o.min_contrast) return std::nullopt;
  fit.setLeftSamples(std::move(kept), std::move(grey));

  CoverPlane out;
  Params best{0, 0, 0};
  out.ncc_before = fit.score(best);
  double best_score = out.ncc_before;
  // Coarse scan of a common displacement (the book nearer or farther as a whole).
  for (double t = -o.scan_px; t <= o.scan_px + 1e-9; t += o.scan_step_px) {
    if (std::abs(t) < 1e-9) continue;
    const Params p{t, t, t};
    const double sc = fit.score(p);
    if (sc > best_score) best_score = sc, best = p;
  }
  // Compass search on the three displacements.
  double step = o.scan_step_px / 2;
  while (step >= o.final_step_px && fit.evaluations + 6 <= o.max_evaluations) {
    Params next = best;
    double next_score = best_score;
    for (int i = 0; i < 3; ++i)
      for (const double sgn : {-1.0, 1.0}) {
        Params p = best;
        p[i] += sgn * step;
        const double sc = fit.score(p);
        if (sc > next_score) next_score = sc, next = p;
      }
    if (next_score > best_score)
      best = next, best_score = next_score;
    else
      step /= 2;
  }
  // Newton steps on a quadratic model of the correlation around the best point: the compass
  // search ends within its last step of the optimum, wherever its path happened to run.
  for (int iter = 0; iter < 3 && fit.evaluations + 10 <= o.max_evaluations; ++iter) {
    const double h = o.final_step_px;
    auto at = [&](int i, double a, int j, double b) {
      Params p = best;
      p[i] += a;
      p[j] += b;
      return fit.score(p);
    };
    cv::Matx33d H;
    cv::Vec3d g;
    double fp[3], fm[3];
    for (int i = 0; i < 3; ++i) {
      fp[i] = at(i, h, i, 0), fm[i] = at(i, -h, i, 0);
      g[i] = (fp[i] - fm[i]) / (2 * h);
      H(i, i) = (fp[i] - 2 * best_score + fm[i]) / (h * h);
    }
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        H(i, j) = H(j, i) = (at(i, h, j, h) - fp[i] - fp[j] + best_score) / (h * h);
    cv::Matx33d Hn = -H;  // positive definite at a maximum
    cv::Vec3d step;
    if (!cv::solve(Hn, g, step, cv::DECOMP_CHOLESKY)) break;
    if (cv::norm(step) > 4 * h) step *= 4 * h / cv::norm(step);
    const Params p{best[0] + step[0], best[1] + step[1], best[2] + step[2]};
    const double sc = fit.score(p);
    if (!(sc > best_score)) break;
    best = p, best_score = sc;
    if (cv::norm(step) < 0.01 * h) break;
  }
  out.ncc_after = best_score;
  out.evaluations = fit.evaluations;
  if (!(out.ncc_after >= out.ncc_before + o.min_gain)) return std::nullopt;
  if (!fit.rightCorners(best, &out.ideal_right)) return std::nullopt;
  for (int i = 0; i < 4; ++i)
    out.max_shift_px = std::max(out.max_shift_px, cv::norm(out.ideal_right[i] - ir[i]));
  if (out.max_shift_px > o.max_shift_px) return std::nullopt;
  return out;
}

std::optional<double> levelCoverHeight(const camera::StereoCalibration& calib,
                                       const cv::Mat& grey_L, const cv::Mat& grey_R,
                                       const Quad& ideal_left, const Plane& desk, double lo_m,
                                       double hi_m, const LevelCoverOptions& o) {
  if (grey_L.empty() || grey_R.empty() || grey_L.type() != CV_8UC1 || grey_R.type() != CV_8UC1)
    throw Error(ErrorCode::kBadImage, "level cover height: grey 8-bit images needed");
  if (!(o.grid >= 4) || !(o.inset >= 0 && o.inset < 0.5) || !(o.step_m > 0) || !(hi_m >= lo_m) ||
      !std::isfinite(lo_m) || !std::isfinite(hi_m))
    throw Error(ErrorCode::kBadArgument, "level cover height: bad options or height range");
  // The interior's grid in ideal left pixels, and the grey values it samples (delivered pixels).
  const std::vector<cv::Point2d> grid = interiorGrid(ideal_left, o.grid, o.inset);
  const std::vector<cv::Point2d> at_left = calib.distortLeft(grid);
  std::vector<double> a(grid.size());
  double mean = 0, var = 0;
  int n = 0;
  for (size_t i = 0; i < grid.size(); ++i) {
    a[i] = bilinear(grey_L, 0, at_left[i].x, at_left[i].y);
    if (a[i] == a[i]) mean += a[i], var += a[i] * a[i], ++n;
  }
  if (n < static_cast<int>(grid.size()) / 2) return std::nullopt;
  mean /= n;
  if (std::sqrt(std::max(0.0, var / n - mean * mean)) < o.min_contrast) return std::nullopt;
  // Correlation with the right view for the plane at height h: left ray i, C + t dir_i, meets
  // it at t_i = (desk.d + h - n.C) / (n.dir_i), and projects to P_R (C + t_i dir_i) =
  // P_R C + t_i P_R dir_i; the two projections are computed once per grid point, not per height.
  const cv::Vec3d C = camera::StereoCalibration::cameraCentre(calib.P_L);
  const cv::Matx33d M_inv = calib.P_L.get_minor<3, 3>(0, 0).inv();
  const cv::Matx33d M_R = calib.P_R.get_minor<3, 3>(0, 0);
  const cv::Vec3d PC = M_R * C + cv::Vec3d(calib.P_R(0, 3), calib.P_R(1, 3), calib.P_R(2, 3));
  const double nC = desk.n.dot(C);
  std::vector<cv::Vec3d> P_dir(grid.size());
  std::vector<double> inv_nd(grid.size());  // 0: a ray parallel to the planes
  for (size_t i = 0; i < grid.size(); ++i) {
    const cv::Vec3d dir = M_inv * cv::Vec3d(grid[i].x, grid[i].y, 1.0);
    const double nd = desk.n.dot(dir);
    inv_nd[i] = std::abs(nd) < 1e-12 ? 0.0 : 1.0 / nd;
    P_dir[i] = M_R * dir;
  }
  std::vector<cv::Point2d> right(grid.size());
  std::vector<double> b(grid.size());
  auto ncc = [&](double h) {
    const double dist = desk.d + h - nC;
    for (size_t i = 0; i < grid.size(); ++i) {
      if (inv_nd[i] == 0.0) {
        right[i] = {-1e9, -1e9};
        continue;
      }
      const cv::Vec3d x = PC + P_dir[i] * (dist * inv_nd[i]);
      right[i] = {x[0] / x[2], x[1] / x[2]};
    }
    if (calib.lens_R) {
      const std::vector<cv::Point2d> at_right = calib.distortRight(right);
      for (size_t i = 0; i < grid.size(); ++i) b[i] = bilinear(grey_R, 0, at_right[i].x, at_right[i].y);
    } else {
      for (size_t i = 0; i < grid.size(); ++i) b[i] = bilinear(grey_R, 0, right[i].x, right[i].y);
    }
    return sampledNcc(a, b);
  };
  const int steps = static_cast<int>(std::floor((hi_m - lo_m) / o.step_m)) + 1;
  if (steps > 10000) throw Error(ErrorCode::kBadArgument, "level cover height: range too wide for its step");
  std::vector<double> score(static_cast<size_t>(steps));
  int best = 0;
  for (int s = 0; s < steps; ++s) {
    score[static_cast<size_t>(s)] = ncc(lo_m + s * o.step_m);
    if (score[static_cast<size_t>(s)] > score[static_cast<size_t>(best)]) best = s;
  }
  if (!(score[static_cast<size_t>(best)] >= o.min_ncc)) return std::nullopt;
  double h = lo_m + best * o.step_m;
  if (best > 0 && best + 1 < steps) {
    const double l = score[static_cast<size_t>(best - 1)], c = score[static_cast<size_t>(best)],
                 r = score[static_cast<size_t>(best + 1)];
    const double den = l - 2 * c + r;
    if (den < 0) h += o.step_m * std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
  }
  return h;
}

}  // namespace rovis::stereo
