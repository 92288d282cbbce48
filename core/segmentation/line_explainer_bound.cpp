// The explain-away's bound (line_explainer.h): the aligned-vote accumulator, per angle cell and
// part of the walk, that each edge pixel votes into (voteAligned) and claims take their votes
// out of (unvote), in float with OpenCV's Hough arithmetic.
#include "segmentation/line_explainer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if ROVIS_EXPLAINER_AVX2
#include <immintrin.h>
#endif

namespace rovis::segmentation {
namespace {

std::atomic<bool> g_allow_avx2{true};

// Undirected angle between two directions in [0, pi), in float as the tables are.
float apartF(float a, float b) {
  const float d = std::abs(a - b);
  return std::min(d, static_cast<float>(CV_PI) - d);
}

}  // namespace

bool LineExplainer::allowAvx2(bool allow) { return g_allow_avx2.exchange(allow); }

bool LineExplainer::avx2Usable() {
#if ROVIS_EXPLAINER_AVX2
  __builtin_cpu_init();  // needed only before main(); harmless after
  return g_allow_avx2.load() && __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

void LineExplainer::buildBoundTables(int cols, int rows) {
  const float step = static_cast<float>(CV_PI / 180.0);
  num_angle_ = cvRound(CV_PI / step);
  num_rho_ = cvRound(((cols + rows) * 2 + 1) / 1.0f);
  // OpenCV's tables: the angle accumulated in float, its sin and cos rounded to float.
  std::vector<float> tab_sin, tab_cos, tab_theta;
  float ang = 0.0f;
  for (int n = 0; n < num_angle_; ang += step, ++n) {
    tab_sin.push_back(static_cast<float>(std::sin(static_cast<double>(ang))));
    tab_cos.push_back(static_cast<float>(std::cos(static_cast<double>(ang))));
    tab_theta.push_back(ang);
  }
  // The walk's direction per cell (steep: steps in y), as explain() decides it from the
  // maximum's angle (cell times step in float, as cv::HoughLines gives it), and the bands
  // of columns (walks along rows) or rows (steep walks) that cut a walk into kParts parts.
  steep_.assign(static_cast<size_t>(num_angle_), 0);
  for (int n = 0; n < num_angle_; ++n) {
    const double theta = static_cast<double>(static_cast<float>(n) * step);
    steep_[static_cast<size_t>(n)] = std::abs(std::sin(theta)) < std::abs(std::cos(theta));
  }
  part_x_.resize(static_cast<size_t>(cols));
  part_y_.resize(static_cast<size_t>(rows));
  for (int x = 0; x < cols; ++x)
    part_x_[static_cast<size_t>(x)] = static_cast<uint8_t>(x * kParts / cols);
  for (int y = 0; y < rows; ++y)
    part_y_[static_cast<size_t>(y)] = static_cast<uint8_t>(y * kParts / rows);
  // One more cell at the end: where addToCells() sends the delta of the cells it leaves as they
  // are.
  aligned_.assign((static_cast<size_t>(num_angle_) * (num_rho_ + 2) + 1) * kParts, 0);
  dummy_cell_ = static_cast<int>(static_cast<size_t>(num_angle_) * (num_rho_ + 2) * kParts);
  // The tables again, wrapped around: entry ext_offset_ + n for any n within the vote span
  // of a cell (addToCells() then runs over contiguous entries).
  const float tol = static_cast<float>(o_.alignment_tol_deg * CV_PI / 180.0 + 1e-5);
  ext_offset_ = static_cast<int>(std::ceil(tol / step)) + 2;
  const size_t ext = static_cast<size_t>(num_angle_ + 2 * ext_offset_);
  ext_theta_.resize(ext);
  ext_cos_.resize(ext);
  ext_sin_.resize(ext);
  ext_row_.resize(ext);
  ext_steep_.resize(ext);
  for (size_t j = 0; j < ext; ++j) {
    const int n = ((static_cast<int>(j) - ext_offset_) % num_angle_ + num_angle_) % num_angle_;
    const size_t u = static_cast<size_t>(n);
    ext_theta_[j] = tab_theta[u];
    ext_cos_[j] = tab_cos[u];
    ext_sin_[j] = tab_sin[u];
    ext_row_[j] = (n * (num_rho_ + 2) + 1 + (num_rho_ - 1) / 2) * kParts;
    ext_steep_[j] = steep_[u] ? -1 : 0;
  }
}

void LineExplainer::voteAligned(int x, int y, float ga, int sign) {
  // Every cell within tol of the gradient direction (either side, wrapping at pi).
  addToCells(aligned_.data(), x, y, ga, -std::numeric_limits<float>::infinity(), sign);
}

#if ROVIS_EXPLAINER_AVX2
// addToCells()'s cells eight at a time where the CPU has AVX2 (checked once, in the constructor):
// the same single-precision operations lane by lane as its four-cell loop (no fused
// multiply-add: the target is AVX2 alone). Returns the number of cells done (a multiple of 8).
__attribute__((target("avx2"))) int LineExplainer::addToCellsEight(int16_t* table, int j0,
                                                                   int count, float ga, float limit,
                                                                   float fx, float fy, int part_x,
                                                                   int part_y, int delta) {
  const float pi = static_cast<float>(CV_PI);
  const float tol = static_cast<float>(o_.alignment_tol_deg * CV_PI / 180.0 + 1e-5);
  const __m256 v_ga = _mm256_set1_ps(ga), v_pi = _mm256_set1_ps(pi), v_tol = _mm256_set1_ps(tol),
               v_limit = _mm256_set1_ps(limit), v_fx = _mm256_set1_ps(fx),
               v_fy = _mm256_set1_ps(fy), v_sign = _mm256_set1_ps(-0.0f);
  const __m256i v_part_x = _mm256_set1_epi32(part_x), v_part_y = _mm256_set1_epi32(part_y),
                v_dummy = _mm256_set1_epi32(dummy_cell_);
  alignas(32) int e8[8];
  const int16_t d16 = static_cast<int16_t>(delta);
  int k = 0;
  for (; k + 8 <= count; k += 8) {
    const size_t j = static_cast<size_t>(j0 + k);
    const __m256 d = _mm256_andnot_ps(v_sign, _mm256_sub_ps(v_ga, _mm256_loadu_ps(&ext_theta_[j])));
    const __m256 a = _mm256_min_ps(d, _mm256_sub_ps(v_pi, d));
    const __m256 kept =
        _mm256_or_ps(_mm256_cmp_ps(a, v_tol, _CMP_GT_OQ), _mm256_cmp_ps(a, v_limit, _CMP_LT_OQ));
    if (_mm256_movemask_ps(kept) == 0xFF) continue;
    const __m256 v = _mm256_add_ps(_mm256_mul_ps(v_fx, _mm256_loadu_ps(&ext_cos_[j])),
                                   _mm256_mul_ps(v_fy, _mm256_loadu_ps(&ext_sin_[j])));
    const __m256i steep = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&ext_steep_[j]));
    const __m256i part = _mm256_blendv_epi8(v_part_x, v_part_y, steep);
    const __m256i e = _mm256_add_epi32(
        _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(&ext_row_[j])),
                         _mm256_slli_epi32(_mm256_cvtps_epi32(v), kPartsLog2)),
        part);
    _mm256_store_si256(reinterpret_cast<__m256i*>(e8),
                       _mm256_blendv_epi8(e, v_dummy, _mm256_castps_si256(kept)));
    for (int q = 0; q < 8; ++q) table[e8[q]] += d16;
  }
  return k;
}
#endif

void LineExplainer::unvote(const cv::Point& p, float owner) {
  // The walk counts a claimed pixel for a line only if the line explains its gradient better
  // than the owner by merge_angle_deg: apart(ga, theta) + max_dt < apart(ga, owner). Every cell
  // the pixel voted for that cannot pass this (with a margin for float angles) loses its vote.
  // Float angles, as in voteAligned() (the same cells), with margins of 1e-5 rad against the
  // walk's double arithmetic.
  const double max_dt = o_.merge_angle_deg * CV_PI / 180.0;
  const float ga = gang_.at<float>(p);
  const float limit = static_cast<float>(apartF(ga, owner) - max_dt + 1e-5);
  addToCells(bound_.data(), p.x, p.y, ga, limit, -1);
}

void LineExplainer::addToCells(int16_t* table, int x, int y, float ga, float limit, int delta) {
  // The cells' angles are accumulated in float like OpenCV's table, the maxima's are products;
  // tol is a little wider than the walk's test, so that the bound is never below the walk.
  const float step = static_cast<float>(CV_PI / 180.0);
  const float tol = static_cast<float>(o_.alignment_tol_deg * CV_PI / 180.0 + 1e-5);
  const int centre = cvRound(ga / step);
  const int span = static_cast<int>(std::ceil(tol / step)) + 1;
  const float fx = static_cast<float>(x), fy = static_cast<float>(y);
  const int part_x = part_x_[static_cast<size_t>(x)], part_y = part_y_[static_cast<size_t>(y)];
  // The cells centre - span .. centre + span through the wrapped tables (ext_*: no wrap test).
  const int j0 = centre - span + ext_offset_, count = 2 * span + 1;
  // Entry of cell j of the wrapped tables at rho index r (cvRound of the pixel's rho there).
  auto entry = [&](int j, int r) {
    return ext_row_[static_cast<size_t>(j)] + r * kParts +
           (ext_steep_[static_cast<size_t>(j)] ? part_y : part_x);
  };
  int k = 0;
#if ROVIS_EXPLAINER_AVX2
  if (avx2_) k = addToCellsEight(table, j0, count, ga, limit, fx, fy, part_x, part_y, delta);
#endif
#if defined(__SSE2__)
  // Four cells at a time: the same single-precision operations (cvRound is round-to-nearest as
  // _mm_cvtps_epi32), the entries computed alongside; a cell left as it is gets its delta in the
  // dummy entry, so the four additions need no branch.
  const __m128 v_ga = _mm_set1_ps(ga), v_pi = _mm_set1_ps(static_cast<float>(CV_PI)),
               v_tol = _mm_set1_ps(tol), v_limit = _mm_set1_ps(limit), v_fx = _mm_set1_ps(fx),
               v_fy = _mm_set1_ps(fy), v_sign = _mm_set1_ps(-0.0f);
  const __m128i v_part_x = _mm_set1_epi32(part_x), v_part_y = _mm_set1_epi32(part_y),
                v_dummy = _mm_set1_epi32(dummy_cell_);
  alignas(16) int e4[4];
  const int16_t d16 = static_cast<int16_t>(delta);
  for (; k + 4 <= count; k += 4) {
    const size_t j = static_cast<size_t>(j0 + k);
    const __m128 d = _mm_andnot_ps(v_sign, _mm_sub_ps(v_ga, _mm_loadu_ps(&ext_theta_[j])));
    const __m128 a = _mm_min_ps(d, _mm_sub_ps(v_pi, d));
    // Not voted (a > tol) or still countable (a < limit): left as it is.
    const __m128 kept = _mm_or_ps(_mm_cmpgt_ps(a, v_tol), _mm_cmplt_ps(a, v_limit));
    if (_mm_movemask_ps(kept) == 0xF) continue;
    const __m128 v = _mm_add_ps(_mm_mul_ps(v_fx, _mm_loadu_ps(&ext_cos_[j])),
                                _mm_mul_ps(v_fy, _mm_loadu_ps(&ext_sin_[j])));
    const __m128i steep = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&ext_steep_[j]));
    const __m128i part =
        _mm_or_si128(_mm_and_si128(steep, v_part_y), _mm_andnot_si128(steep, v_part_x));
    const __m128i e =
        _mm_add_epi32(_mm_add_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(&ext_row_[j])),
                                    _mm_slli_epi32(_mm_cvtps_epi32(v), kPartsLog2)),
                      part);
    const __m128i keep = _mm_castps_si128(kept);
    _mm_store_si128(reinterpret_cast<__m128i*>(e4),
                    _mm_or_si128(_mm_and_si128(keep, v_dummy), _mm_andnot_si128(keep, e)));
    table[e4[0]] += d16;
    table[e4[1]] += d16;
    table[e4[2]] += d16;
    table[e4[3]] += d16;
  }
#endif
  for (; k < count; ++k) {
    const int j = j0 + k;
    const float a = apartF(ga, ext_theta_[static_cast<size_t>(j)]);
    if (a > tol) continue;    // it did not vote there
    if (a < limit) continue;  // it may still count there
    table[entry(j, cvRound(fx * ext_cos_[static_cast<size_t>(j)] +
                           fy * ext_sin_[static_cast<size_t>(j)]))] += static_cast<int16_t>(delta);
  }
}

}  // namespace rovis::segmentation
