#include "segmentation/line_explainer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <opencv2/imgproc.hpp>

#include "common/cell_trig.h"
#include "common/error.h"

namespace rovis::segmentation {
namespace {

// Angle between two lines' directions, in [0, pi/2] (theta and theta - pi are one line).
double angleApart(const Line& a, const Line& b) {
  const double dt = std::abs(a.theta - b.theta);
  return dt > CV_PI / 2 ? CV_PI - dt : dt;
}

}  // namespace

LineExplainer::LineExplainer(const cv::Mat& edges, const cv::Mat& dx, const cv::Mat& dy,
                             const BoundaryOptions& o, bool pruning)
    : o_(o), pruning_(pruning) {
  avx2_ = avx2Usable();
  reset(edges, dx, dy);
}

namespace {

float gradientAngle(short gx, short gy) {
  float t = std::atan2(static_cast<float>(gy), static_cast<float>(gx));
  if (t < 0) t += static_cast<float>(CV_PI);
  if (t >= static_cast<float>(CV_PI)) t -= static_cast<float>(CV_PI);
  return t;
}

}  // namespace

void LineExplainer::reset(const cv::Mat& edges, const cv::Mat& dx, const cv::Mat& dy) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Upper bound of a maximum's own evidence: its aligned pixels within 1 px, counted by an
  // accumulator that lets each edge pixel vote only for the angles its gradient is aligned
  // with (1 px, 1 degree cells, cv::HoughLines' arithmetic), counted per part of the walk
  // (see buildBoundTables()). Most maxima at low T_H run through texture and are dismissed
  // without a walk or part-way through it; the result is the same as walking.
  bound_ready_ = pruning_ && o_.rho_step_px == 1.0 && o_.theta_step_deg == 1.0;
  const bool incremental = !edges_.empty() && edges_.size() == edges.size() &&
                           dx.data == dx_.data && dy.data == dy_.data;
  if (incremental) {
    // Same derivatives, other edges (the next T_H of a surface): undo the last claims, then
    // update only the pixels whose edge state changed.
    startOver();
    for (int y = 0; y < edges.rows; ++y) {
      const uchar* o = edges_.ptr<uchar>(y);
      const uchar* e = edges.ptr<uchar>(y);
      float* a = gang_.ptr<float>(y);
      for (int x = 0; x < edges.cols; ++x) {
        if ((o[x] != 0) == (e[x] != 0)) continue;
        if (e[x]) {
          const short gx = dx.ptr<short>(y)[x], gy = dy.ptr<short>(y)[x];
          if (gx == 0 && gy == 0) continue;
          a[x] = gradientAngle(gx, gy);
          if (bound_ready_) voteAligned(x, y, a[x], 1);
        } else if (a[x] == a[x]) {
          if (bound_ready_) voteAligned(x, y, a[x], -1);
          a[x] = nan;
        }
      }
    }
    edges_ = edges;
  } else {
    edges_ = edges;
    dx_ = dx;
    dy_ = dy;
    claimed_list_.clear();
    startOver();
    // Buffers are reused from one reset to the next (allocating large images is slow).
    // Direction (theta) of the strongest line that claimed each pixel, NaN for none.
    claimed_.create(edges.size(), CV_32F);
    claimed_.setTo(cv::Scalar(nan));
    // Gradient direction of every edge pixel, in [0, pi): the alignment and ownership tests
    // below are then angle comparisons.
    gang_.create(edges.size(), CV_32F);
    gang_.setTo(cv::Scalar(nan));
    for (int y = 0; y < edges.rows; ++y) {
      const uchar* e = edges.ptr<uchar>(y);
      const short* gx = dx.ptr<short>(y);
      const short* gy = dy.ptr<short>(y);
      float* a = gang_.ptr<float>(y);
      for (int x = 0; x < edges.cols; ++x)
        if (e[x] && (gx[x] != 0 || gy[x] != 0)) a[x] = gradientAngle(gx[x], gy[x]);
    }
    if (bound_ready_) {
      buildBoundTables(edges.cols, edges.rows);
      for (int y = 0; y < edges.rows; ++y) {
        const float* a = gang_.ptr<float>(y);
        for (int x = 0; x < edges.cols; ++x)
          if (a[x] == a[x]) voteAligned(x, y, a[x], 1);
      }
    }
  }
  // Claims only lower the working copy; the edges' own votes stay for the next reset.
  if (bound_ready_) bound_ = aligned_;
  // Which gradient directions lie within one row above or below (for walks along rows) or one
  // column left or right (steep walks): one look-up skips a step with nothing a walk at that
  // angle can count or bridge, as most steps are.
  dir_bits_.create(edges.size(), CV_8U);
  for (int y = 0; y < edges.rows; ++y) {
    const float* a = gang_.ptr<float>(y);
    uchar* b = dir_bits_.ptr<uchar>(y);
    for (int x = 0; x < edges.cols; ++x) b[x] = directionBit(a[x]);
  }
  near_v_.create(edges.size(), CV_8U);
  near_h_.create(edges.size(), CV_8U);
  for (int y = 0; y < edges.rows; ++y) nearRow(y, 0, edges.cols);
}

uchar LineExplainer::directionBit(float ga) {
  if (!(ga == ga)) return 0;  // no edge, or no gradient: nothing counts
  const int bin = std::clamp(static_cast<int>(ga * static_cast<float>(kDirections / CV_PI)), 0,
                             kDirections - 1);
  return static_cast<uchar>(1u << bin);
}

uchar LineExplainer::directionMask(double theta) const {
  // Bins holding a gradient within reach of theta (aligned or bridging), with a margin for the
  // float bins.
  const double reach = std::max(o_.alignment_tol_deg, o_.bridge_tol_deg) * CV_PI / 180.0 + 1e-3;
  const double w = CV_PI / kDirections;
  uchar mask = 0;
  for (int b = 0; b < kDirections; ++b) {
    // Distance on the half circle from theta to the bin [b w, (b + 1) w).
    const double lo = b * w, hi = (b + 1) * w;
    double d = 0;
    if (theta < lo || theta > hi) {
      auto apart = [](double u, double v) {
        const double e = std::abs(u - v);
        return std::min(e, CV_PI - e);
      };
      d = std::min(apart(theta, lo), apart(theta, hi));
    }
    if (d <= reach) mask = static_cast<uchar>(mask | (1u << b));
  }
  return mask;
}

void LineExplainer::nearRow(int y, int x_from, int x_to) {
  const int W = dir_bits_.cols, H = dir_bits_.rows;
  const uchar* up = y > 0 ? dir_bits_.ptr<uchar>(y - 1) : nullptr;
  const uchar* mid = dir_bits_.ptr<uchar>(y);
  const uchar* down = y + 1 < H ? dir_bits_.ptr<uchar>(y + 1) : nullptr;
  uchar* v = near_v_.ptr<uchar>(y);
  uchar* h = near_h_.ptr<uchar>(y);
  for (int x = std::max(x_from, 0); x < std::min(x_to, W); ++x) {
    v[x] = static_cast<uchar>(mid[x] | (up ? up[x] : 0) | (down ? down[x] : 0));
    h[x] = static_cast<uchar>(mid[x] | (x > 0 ? mid[x - 1] : 0) | (x + 1 < W ? mid[x + 1] : 0));
  }
}

void LineExplainer::startOver() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const auto& p : claimed_list_) claimed_.at<float>(p) = nan;
  claimed_list_.clear();
  claimers_.clear();
  claimer_spans_.clear();
  bucket_width_ = std::max(o_.merge_angle_deg, 1.0) * CV_PI / 180.0;
  const size_t buckets = static_cast<size_t>(std::ceil(CV_PI / bucket_width_));
  claimer_buckets_.resize(buckets);
  for (auto& b : claimer_buckets_) b.clear();
}

void LineExplainer::resetRemoving(const cv::Mat& edges, const int* begin, const int* end) {
  if (edges_.empty() || edges.size() != edges_.size() || edges.type() != CV_8UC1)
    throw Error(ErrorCode::kBadArgument,
                "line explainer: removing pixels needs edges of the last map's size");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  startOver();
  const int W = edges.cols, H = edges.rows;
  for (const int* q = begin; q != end; ++q) {
    const int x = *q % W, y = *q / W;
    float& a = gang_.ptr<float>(y)[x];
    if (a == a) {
      if (bound_ready_) voteAligned(x, y, a, -1);
      a = nan;
    }
  }
  edges_ = edges;
  if (bound_ready_) bound_ = aligned_;
  // The direction maps where a removed pixel was in reach.
  for (const int* q = begin; q != end; ++q) dir_bits_.ptr<uchar>(*q / W)[*q % W] = 0;
  for (const int* q = begin; q != end; ++q) {
    const int x = *q % W, y = *q / W;
    for (int d = -1; d <= 1; ++d)
      if (y + d >= 0 && y + d < H) nearRow(y + d, x - 1, x + 2);
  }
}

int LineExplainer::bucketOf(double theta) const {
  const int nb = static_cast<int>(claimer_buckets_.size());
  return std::clamp(static_cast<int>(std::floor(theta / bucket_width_)), 0, nb - 1);
}

int LineExplainer::explain(const cv::Vec3f& maximum) {
  const BoundaryOptions& o = o_;
  const cv::Mat& edges = edges_;
  const double tol = o.alignment_tol_deg * CV_PI / 180.0;
  const double bridge_tol = o.bridge_tol_deg * CV_PI / 180.0;
  auto apart = [](double a, double b) {  // undirected angle between two directions in [0, pi)
    const double d = std::abs(a - b);
    return std::min(d, CV_PI - d);
  };
  const double max_dt = o.merge_angle_deg * CV_PI / 180.0;
  const int need = o.min_line_px;
  // Too few votes to be a line at all: no walk, no claim (so any walk may stop here).
  if (maximum[2] <= need) return 0;
  // Upper bound of the pixels the walk can count (every one of them voted in these cells and
  // kept its vote); the walk stops once the rest of it cannot lift the run above `need`.
  int bound = std::numeric_limits<int>::max();
  // rest[k]: the countable pixels of the walk's parts k and later, where known.
  std::array<int, kParts> rest;
  rest.fill(std::numeric_limits<int>::max());
  int cell_n = -1;
  if (bound_ready_) {
    const int n = cvRound(maximum[1] / static_cast<float>(CV_PI / 180.0));
    const int r = cvRound(maximum[0]) + (num_rho_ - 1) / 2;
    if (n >= 0 && n < num_angle_ && r >= 0 && r < num_rho_) {
      const int16_t* a = &bound_[(static_cast<size_t>(n) * (num_rho_ + 2) + r + 1) * kParts];
      int sum = 0;
      for (int k = kParts - 1; k >= 0; --k) {
        sum += a[k - kParts] + a[k] + a[k + kParts];
        rest[static_cast<size_t>(k)] = sum;
      }
      bound = sum;
      if (bound <= need) return 0;
      cell_n = n;
    }
  }
  const double rho = maximum[0], theta = maximum[1];
  // A near-duplicate of a stronger line is not walked (it would be dropped after the walk): within
  // merge_angle_deg of it and within merge_distance_px of both ends of its evidence. Judged where
  // the stronger line has its pixels, not by (rho, theta): 500 px from the ROI's origin two
  // lines 1 degree and 1 px apart in (rho, theta) are 8 px apart, a border and its side face.
  Line l;
  l.theta = theta;
  l.rho = rho;
  double c, s;  // cos and sin of theta
  cellCosSin(maximum[1], &c, &s);
  // Line::distance() with c and s computed once.
  const auto distance = [&](const cv::Point2d& p) { return p.x * c + p.y * s - rho; };
  const int nb = static_cast<int>(claimer_buckets_.size());
  const int b0 = bucketOf(theta);
  for (int db = -1; db <= 1; ++db)
    for (int k : claimer_buckets_[static_cast<size_t>(((b0 + db) % nb + nb) % nb)]) {
      if (angleApart(l, claimers_[static_cast<size_t>(k)]) > max_dt) continue;
      const auto& span = claimer_spans_[static_cast<size_t>(k)];
      if (std::abs(distance(span[0])) <= o.merge_distance_px &&
          std::abs(distance(span[1])) <= o.merge_distance_px)
        return 0;
    }
  // Room for three pixels per step plus the one the branch-free store writes past the count.
  const size_t own_room = 3 * static_cast<size_t>(std::max(edges.rows, edges.cols)) + 1;
  if (own_.size() < own_room) own_.resize(own_room);
  // Fresh evidence counts in runs: pixels more than max_gap_px apart (along the walk) start a
  // new run, and the line's evidence is its longest run. A long line through texture or wood
  // grain collects scattered votes across the whole ROI; a border's are contiguous.
  // The walk's result: its longest run, the steps where that run starts and ends (its span,
  // for the near-duplicate test), and how many of own_ it filled.
  struct WalkResult {
    int fresh, best_a, best_b;
    size_t count;
  };
  const bool steep = std::abs(s) < std::abs(c);  // closer to vertical: step in y
  // The parts split where the cell's votes do (the same direction; else no split).
  const bool split = cell_n >= 0 && (steep_[static_cast<size_t>(cell_n)] != 0) == steep;
  const std::vector<uint8_t>& part_of = steep ? part_y_ : part_x_;
  const int n = steep ? edges.rows : edges.cols, m = steep ? edges.cols : edges.rows;
  // Minor coordinate along the walk: minor(i) = m0 + i * dm. Each step visits its own row (or
  // column), so no pixel is seen twice by one line.
  const double m0 = steep ? rho / c : rho / s, dm = steep ? -s / c : -c / s;
  // Steps where the line is within the image (minor in [-1.5, m + 0.5)).
  int i_lo = 0, i_hi = n;
  if (std::abs(dm) > 1e-12) {
    double a = (-1.5 - m0) / dm, b = (m + 0.5 - m0) / dm;
    if (a > b) std::swap(a, b);
    i_lo = static_cast<int>(std::clamp(std::floor(a), 0.0, static_cast<double>(n)));
    i_hi = static_cast<int>(std::clamp(std::ceil(b) + 1, 0.0, static_cast<double>(n)));
  } else if (m0 < -1.5 || m0 >= m + 0.5) {
    i_hi = 0;
  }
  // The walk, compiled once per direction (steep: step i is row i, the three pixels lie along
  // it; else step i is column i, the pixels lie in three rows). Same arithmetic either way.
  const auto walk = [&](auto steep_tag) {
    constexpr bool kSteep = decltype(steep_tag)::value;
    // The walk's state in locals (stores into own could otherwise alias it).
    int fresh = 0, run = 0, last = -1000000, run_start = 0, best_a = 0, best_b = 0;
    int in_part = 0;  // the part whose start the walk has passed
    int bound_left = bound;
    size_t count = 0;
    cv::Point* const own = own_.data();
    const int max_gap = o.max_gap_px;
    const float* const gang = gang_.ptr<float>(0);
    const float* const claimed = claimed_.ptr<float>(0);
    const size_t row = gang_.step1();  // floats per row (claimed_ has the same layout)
    const cv::Mat& near_map = kSteep ? near_h_ : near_v_;
    const uchar reach = directionMask(theta);
    const uchar* const near_data = near_map.ptr<uchar>(0);
    const size_t near_step = near_map.step1();
#if defined(__SSE2__)
    const __m128d v_m0 = _mm_set1_pd(m0), v_dm = _mm_set1_pd(dm);
    const __m128i v_minus1 = _mm_set1_epi32(-1), v_m = _mm_set1_epi32(m);
#endif
    const int cols = edges.cols, rows = edges.rows;
#if defined(__SSE2__)
    const double nan_d = std::numeric_limits<double>::quiet_NaN();
    const __m128d v_sign = _mm_set1_pd(-0.0), v_c = _mm_set1_pd(c), v_s = _mm_set1_pd(s),
                  v_rho = _mm_set1_pd(rho), v_one = _mm_set1_pd(1.0), v_pi = _mm_set1_pd(CV_PI),
                  v_theta = _mm_set1_pd(theta), v_tol = _mm_set1_pd(tol),
                  v_bridge = _mm_set1_pd(bridge_tol), v_dt = _mm_set1_pd(max_dt);
#endif
    // Blocks of steps: first which steps have a pixel within reach whose gradient direction the
    // walk can count or bridge (near_v_ / near_h_), as a bit mask without branches, then only
    // those steps, one by one (a step without one changes nothing; a coin-toss branch per step
    // cost more than the rest of an empty step).
    constexpr int kBlock = 32;
    int mcs[kBlock];
    for (int i0 = i_lo; i0 < i_hi; i0 += kBlock) {
      // In a later part only its pixels and those of the parts after it are left to count (a
      // part that starts inside the block counts from the next block on: a looser bound).
      if (split && part_of[static_cast<size_t>(i0)] != in_part) {
        in_part = part_of[static_cast<size_t>(i0)];
        bound_left = std::min(bound_left, rest[static_cast<size_t>(in_part)]);
      }
      // Cannot become a line any more: neither the steps left nor the countable pixels left
      // (bound minus those counted) can lift the current run above `need`. Tested per block:
      // a walk that could stop inside one goes on to its end, with the same result.
      if (std::max(fresh, run + std::min(i_hi - i0, bound_left)) <= need) break;
      const int i1 = std::min(i0 + kBlock, i_hi);
      uint32_t mask = 0;
      int i = i0;
#if defined(__SSE2__)
      // Four steps at a time: m0 + i * dm in double and rounded to nearest as cvRound does
      // (_mm_cvtpd_epi32), the look-ups one by one.
      for (; i + 4 <= i1; i += 4) {
        const __m128i lo =
            _mm_cvtpd_epi32(_mm_add_pd(_mm_mul_pd(_mm_set_pd(i + 1, i), v_dm), v_m0));
        const __m128i hi =
            _mm_cvtpd_epi32(_mm_add_pd(_mm_mul_pd(_mm_set_pd(i + 3, i + 2), v_dm), v_m0));
        const __m128i mc4 = _mm_unpacklo_epi64(lo, hi);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(&mcs[i - i0]), mc4);
        const __m128i inside =
            _mm_and_si128(_mm_cmpgt_epi32(mc4, v_minus1), _mm_cmplt_epi32(mc4, v_m));
        alignas(16) int c4[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(c4), _mm_and_si128(mc4, inside));
        const int outside = ~_mm_movemask_ps(_mm_castsi128_ps(inside));
        for (int q = 0; q < 4; ++q) {
          const uchar any =
              kSteep
                  ? near_data[static_cast<size_t>(i + q) * near_step + static_cast<size_t>(c4[q])]
                  : near_data[static_cast<size_t>(c4[q]) * near_step + static_cast<size_t>(i + q)];
          mask |= static_cast<uint32_t>((outside >> q & 1) | ((any & reach) != 0)) << (i + q - i0);
        }
      }
#endif
      for (; i < i1; ++i) {
        const int mc = cvRound(m0 + i * dm);
        mcs[i - i0] = mc;
        const bool inside = mc >= 0 && mc < m;
        const int mcc = inside ? mc : 0;
        const uchar any = kSteep ? near_map.ptr<uchar>(i)[mcc] : near_map.ptr<uchar>(mcc)[i];
        mask |= static_cast<uint32_t>(!inside | ((any & reach) != 0)) << (i - i0);
      }
      while (mask) {
        const int i = i0 + __builtin_ctz(mask);
        mask &= mask - 1;
        const int mc = mcs[i - i0];
        // The three pixels across the line, without branches on the data (edge or not, aligned or
        // not, claimed or not: in texture each is a coin toss, and mispredicted branches cost more
        // than the arithmetic). NaN angles (no edge) fail every comparison.
        int hits = 0;
        bool bridge = false;
        const auto pixel = [&](int x, int y) {
          const size_t at = static_cast<size_t>(y) * row + static_cast<size_t>(x);
          const float ga = gang[at];
          const float owner = claimed[at];
          const bool near = std::abs(x * c + y * s - rho) <= 1.0;
          const double a_this = apart(ga, theta);
          const bool aligned = near & (a_this <= tol);
          // Tilted but not across it: bridges a gap without counting.
          bridge |= near & (a_this > tol) & (a_this <= bridge_tol);
          // Claimed by a stronger line that explains this pixel's gradient at least as well (with a
          // margin of merge_angle_deg against gradient noise): not evidence for this one (an
          // accumulator side lobe). A border crossing a strong line keeps the shared pixels whose
          // gradient is its own. A claimed pixel keeps its owner: only unclaimed ones are taken.
          const bool unclaimed = !(owner == owner);
          const bool countable = aligned & (unclaimed | (a_this + max_dt < apart(ga, owner)));
          own[count] = cv::Point(x, y);
          count += static_cast<size_t>(aligned & unclaimed);
          hits += countable;
        };
        if (mc >= 1 && mc + 1 < m) {  // all three inside: no bounds tests
#if defined(__SSE2__)
          // The three pixels in two pairs of doubles (the fourth lane a NaN that fails every
          // test): the same double operations as pixel(), lane by lane.
          const int x0 = kSteep ? mc - 1 : i, y0 = kSteep ? i : mc - 1;
          const size_t at0 = static_cast<size_t>(y0) * row + static_cast<size_t>(x0);
          const size_t d1 = kSteep ? 1 : row;  // from one pixel to the next across the line
          const __m128d g_lo = _mm_set_pd(gang[at0 + d1], gang[at0]);
          const __m128d g_hi = _mm_set_pd(nan_d, gang[at0 + 2 * d1]);
          const __m128d o_lo = _mm_set_pd(claimed[at0 + d1], claimed[at0]);
          const __m128d o_hi = _mm_set_pd(nan_d, claimed[at0 + 2 * d1]);
          // Distances to the line: x * c + y * s - rho with x, y of each pixel.
          const __m128d x_lo = kSteep ? _mm_set_pd(x0 + 1, x0) : _mm_set1_pd(x0);
          const __m128d x_hi = _mm_set1_pd(kSteep ? x0 + 2 : x0);
          const __m128d y_lo = kSteep ? _mm_set1_pd(y0) : _mm_set_pd(y0 + 1, y0);
          const __m128d y_hi = _mm_set1_pd(kSteep ? y0 : y0 + 2);
          const auto dist = [&](__m128d x, __m128d y) {
            return _mm_andnot_pd(
                v_sign, _mm_sub_pd(_mm_add_pd(_mm_mul_pd(x, v_c), _mm_mul_pd(y, v_s)), v_rho));
          };
          const auto apart2 = [&](__m128d a, __m128d b) {
            const __m128d d = _mm_andnot_pd(v_sign, _mm_sub_pd(a, b));
            return _mm_min_pd(_mm_sub_pd(v_pi, d), d);  // std::min(d, pi - d)
          };
          const int near_bits = _mm_movemask_pd(_mm_cmple_pd(dist(x_lo, y_lo), v_one)) |
                                _mm_movemask_pd(_mm_cmple_pd(dist(x_hi, y_hi), v_one)) << 2;
          const __m128d a_lo = apart2(g_lo, v_theta), a_hi = apart2(g_hi, v_theta);
          const int aligned = near_bits & (_mm_movemask_pd(_mm_cmple_pd(a_lo, v_tol)) |
                                           _mm_movemask_pd(_mm_cmple_pd(a_hi, v_tol)) << 2);
          const int tilted =
              near_bits &
              (_mm_movemask_pd(
                   _mm_and_pd(_mm_cmpgt_pd(a_lo, v_tol), _mm_cmple_pd(a_lo, v_bridge))) |
               _mm_movemask_pd(_mm_and_pd(_mm_cmpgt_pd(a_hi, v_tol), _mm_cmple_pd(a_hi, v_bridge)))
                   << 2);
          const int unclaimed = _mm_movemask_pd(_mm_cmpunord_pd(o_lo, o_lo)) |
                                _mm_movemask_pd(_mm_cmpunord_pd(o_hi, o_hi)) << 2;
          const int better =
              _mm_movemask_pd(_mm_cmplt_pd(_mm_add_pd(a_lo, v_dt), apart2(g_lo, o_lo))) |
              _mm_movemask_pd(_mm_cmplt_pd(_mm_add_pd(a_hi, v_dt), apart2(g_hi, o_hi))) << 2;
          const int countable = aligned & (unclaimed | better);
          const int taken = aligned & unclaimed;
          for (int k = 0; k < 3; ++k) {
            own[count] = kSteep ? cv::Point(x0 + k, y0) : cv::Point(x0, y0 + k);
            count += static_cast<size_t>(taken >> k & 1);
          }
          hits = (0xE994 >> (2 * countable)) & 3;  // bits set in countable (2 bits per value 0-7)
          bridge = tilted != 0;
#else
          for (int k = -1; k <= 1; ++k) kSteep ? pixel(mc + k, i) : pixel(i, mc + k);
#endif
        } else {
          for (int k = -1; k <= 1; ++k) {
            const int x = kSteep ? mc + k : i;
            const int y = kSteep ? i : mc + k;
            if (x < 0 || y < 0 || x >= cols || y >= rows) continue;
            pixel(x, y);
          }
        }
        bound_left -= hits;
        // One vote per row or column, so that a blob of edge pixels does not count thrice. A step
        // without a hit where the border goes on with its gradient tilted does not break the run.
        // Before the first hit `last` is far back, so a run starts exactly where the gap is too
        // long.
        const bool hit = hits > 0;
        const bool gap_ok = i - last <= max_gap;
        last = (hit | (bridge & gap_ok)) ? i : last;
        run = hit ? (gap_ok ? run + 1 : 1) : run;
        run_start = (hit & !gap_ok) ? i : run_start;
        if (run > fresh) {
          fresh = run;
          best_a = run_start;
          best_b = i;
        }
      }
    }
    return WalkResult{fresh, best_a, best_b, count};
  };
  const WalkResult w = steep ? walk(std::true_type{}) : walk(std::false_type{});
  const int fresh = w.fresh, best_a = w.best_a, best_b = w.best_b;
  const size_t own_count = w.count;
  if (fresh <= need) return 0;
  // own_ holds only pixels that were unclaimed (each once: one row or column per step).
  for (size_t q = 0; q < own_count; ++q) {
    const cv::Point p = own_[q];
    float& owner = claimed_.at<float>(p);
    owner = static_cast<float>(theta);
    claimed_list_.push_back(p);
    // A claimed pixel leaves the bound of the lines it can no longer count for.
    if (bound_ready_) unvote(p, owner);
  }
  claimer_buckets_[static_cast<size_t>(bucketOf(l.theta))].push_back(
      static_cast<int>(claimers_.size()));
  claimers_.push_back(l);
  auto at = [&](int i) {
    const double mc = m0 + i * dm;
    return steep ? cv::Point2d(mc, i) : cv::Point2d(i, mc);
  };
  claimer_spans_.push_back({at(best_a), at(best_b)});
  return fresh;
}

}  // namespace rovis::segmentation
