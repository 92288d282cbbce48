#include "control/quality_measure.h"

#include <algorithm>
#include <cmath>

#include "common/cell_trig.h"
#include "common/error.h"

namespace rovis::control {

void QualityOptions::check() const {
  if (n_max < 1) throw Error(ErrorCode::kBadArgument, "N_max must be at least 1");
  if (!(parallel_tol_deg >= 0 && parallel_tol_deg < 45) ||
      !(perpendicular_tol_deg >= 0 && perpendicular_tol_deg < 45))
    throw Error(ErrorCode::kBadArgument, "candidate angle tolerances must be in [0, 45) degrees");
  if (!(min_side_px >= 0)) throw Error(ErrorCode::kBadArgument, "minimum side must be >= 0 px");
  if (!(alignment_tol_deg > 0 && alignment_tol_deg <= 90))
    throw Error(ErrorCode::kBadArgument, "alignment tolerance must be in (0, 90] degrees");
}

double qualityValue(int lines, int64_t covered, double roi_area, int n_max) {
  if (lines > n_max || roi_area <= 0) return 0.0;
  return std::exp(-static_cast<double>(lines) / n_max) * static_cast<double>(covered) / roi_area;
}

namespace detail {

int PreparedLine::covered(double ta, double tb) const {
  if (ta > tb) std::swap(ta, tb);
  const long n = static_cast<long>(prefix.size()) - 1;
  // The steps nearest to the corners belong to the side (corners are not on the 1 px grid).
  long i0 = static_cast<long>(std::ceil(ta - 0.5 - t0));
  long i1 = static_cast<long>(std::floor(tb + 0.5 - t0));
  i0 = std::max(i0, 0L);
  i1 = std::min(i1, n - 1);
  if (i1 < i0) return 0;
  return prefix[i1 + 1] - prefix[i0];
}

PreparedLine prepareLine(const cv::Vec3f& line, const cv::Mat& edges, const cv::Mat& angles,
                         double alignment_tol_deg) {
  PreparedLine p;
  p.rho = line[0];
  p.theta = line[1];
  cellCosSin(line[1], &p.c, &p.s);
  // x(t) = rho c - t s, y(t) = rho s + t c, clipped to [0, W-1] x [0, H-1].
  const double W = edges.cols - 1, H = edges.rows - 1;
  double lo = -1e18, hi = 1e18;
  auto slab = [&](double base, double slope, double max) {
    if (std::abs(slope) < 1e-12) {
      if (base < 0 || base > max) lo = 1, hi = 0;
      return;
    }
    double a = (0 - base) / slope, b = (max - base) / slope;
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  };
  slab(p.rho * p.c, -p.s, W);
  slab(p.rho * p.s, p.c, H);
  p.prefix.assign(1, 0);
  if (edges.empty() || lo > hi) return p;
  p.t0 = std::ceil(lo);
  const int steps = static_cast<int>(std::floor(hi) - p.t0) + 1;
  const double tol = alignment_tol_deg * CV_PI / 180.0;
  const int cols = edges.cols, rows = edges.rows;
  const uchar* const E = edges.ptr<uchar>(0);
  const size_t e_step = edges.step;
  const float* const A = angles.empty() ? nullptr : angles.ptr<float>(0);
  const size_t a_step = angles.empty() ? 0 : angles.step1();
  auto edge = [&](int x, int y) {
    if (static_cast<unsigned>(x) >= static_cast<unsigned>(cols) ||
        static_cast<unsigned>(y) >= static_cast<unsigned>(rows) ||
        E[static_cast<size_t>(y) * e_step + static_cast<size_t>(x)] == 0)
      return false;
    if (!A) return true;
    // No gradient direction (NaN): fails the comparison.
    const double d = std::abs(
        static_cast<double>(A[static_cast<size_t>(y) * a_step + static_cast<size_t>(x)]) - p.theta);
    return std::min(d, CV_PI - d) <= tol;
  };
  p.prefix.resize(static_cast<size_t>(std::max(steps, 0)) + 1);
  int32_t* const prefix = p.prefix.data();
  int acc = 0;
  for (int i = 0; i < steps; ++i) {
    const double t = p.t0 + i;
    const double x = p.rho * p.c - t * p.s, y = p.rho * p.s + t * p.c;
    // The line's pixel or one of its neighbours across it (Hough lines are quantised).
    if (edge(cvRound(x), cvRound(y)) || edge(cvRound(x + p.c), cvRound(y + p.s)) ||
        edge(cvRound(x - p.c), cvRound(y - p.s)))
      ++acc;
    prefix[i + 1] = acc;
  }
  return p;
}

int relation(const PreparedLine& a, const PreparedLine& b, const QualityOptions& o) {
  double d = std::abs(a.theta - b.theta);
  d = std::min(d, CV_PI - d);
  const double deg = d * 180.0 / CV_PI;
  if (deg <= o.parallel_tol_deg) return 1;
  if (std::abs(deg - 90.0) <= o.perpendicular_tol_deg) return 2;
  return 0;
}

// Intersection of a and b; false when parallel. Symmetric: meet(a, b) and meet(b, a) give the
// same bits (the products commute, the signs flip exactly).
bool meet(const PreparedLine& a, const PreparedLine& b, double* x, double* y) {
  const double det = a.c * b.s - a.s * b.c;
  if (std::abs(det) < 1e-9) return false;
  *x = (a.rho * b.s - b.rho * a.s) / det;
  *y = (b.rho * a.c - a.rho * b.c) / det;
  return true;
}

double along(const PreparedLine& l, double x, double y) { return -x * l.s + y * l.c; }

bool candidate(const PreparedLine& a, const PreparedLine& b, const PreparedLine& c,
               const PreparedLine& d, const cv::Size& roi, const QualityOptions& o,
               int64_t* covered) {
  // Corners a-c, c-b, b-d, d-a.
  const PreparedLine* first[4] = {&a, &c, &b, &d};
  const PreparedLine* second[4] = {&c, &b, &d, &a};
  double X[4], Y[4];
  for (int k = 0; k < 4; ++k) {
    if (!meet(*first[k], *second[k], &X[k], &Y[k])) return false;
    if (X[k] < 0 || Y[k] < 0 || X[k] > roi.width - 1 || Y[k] > roi.height - 1) return false;
  }
  // Side on a: corners 3 (d-a) and 0 (a-c); on c: 0 and 1; on b: 1 and 2; on d: 2 and 3.
  const PreparedLine* side[4] = {&a, &c, &b, &d};
  const int from[4] = {3, 0, 1, 2}, to[4] = {0, 1, 2, 3};
  int64_t sum = 0;
  for (int k = 0; k < 4; ++k) {
    const double t1 = along(*side[k], X[from[k]], Y[from[k]]);
    const double t2 = along(*side[k], X[to[k]], Y[to[k]]);
    if (std::abs(t2 - t1) < o.min_side_px) return false;
    sum += side[k]->covered(t1, t2);
  }
  *covered = sum;
  return true;
}

}  // namespace detail

Quality qualityOf(const cv::Mat& edges, const std::vector<cv::Vec3f>& lines, double roi_area,
                  const QualityOptions& o, const cv::Mat& angles) {
  o.check();
  if (edges.empty() || edges.type() != CV_8UC1)
    throw Error(ErrorCode::kBadArgument, "quality: edge map must be a non-empty CV_8UC1 image");
  if (!(roi_area > 0)) throw Error(ErrorCode::kBadArgument, "quality: ROI area must be positive");
  if (!angles.empty() && (angles.size() != edges.size() || angles.type() != CV_32FC1))
    throw Error(ErrorCode::kBadArgument,
                "quality: gradient angles must be CV_32F, the size of the edges");
  Quality q;
  q.lines = static_cast<int>(lines.size());
  if (q.lines > o.n_max) return q;
  std::vector<detail::PreparedLine> P;
  P.reserve(lines.size());
  for (const auto& l : lines)
    P.push_back(detail::prepareLine(l, edges, angles, o.alignment_tol_deg));
  const size_t n = P.size();
  std::vector<uint8_t> rel(n * n, 0);
  std::vector<std::pair<int, int>> parallel;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const int r = detail::relation(P[i], P[j], o);
      rel[i * n + j] = rel[j * n + i] = static_cast<uint8_t>(r);
      if (r == 1) parallel.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  for (size_t p = 0; p < parallel.size(); ++p)
    for (size_t r = p + 1; r < parallel.size(); ++r) {
      const auto [a, b] = parallel[p];
      const auto [c, d] = parallel[r];
      if (rel[a * n + c] != 2 || rel[a * n + d] != 2 || rel[b * n + c] != 2 || rel[b * n + d] != 2)
        continue;
      int64_t cov = 0;
      if (detail::candidate(P[a], P[b], P[c], P[d], edges.size(), o, &cov)) {
        ++q.candidates;
        q.covered += cov;
      }
    }
  q.y = qualityValue(q.lines, q.covered, roi_area, o.n_max);
  return q;
}

}  // namespace rovis::control
