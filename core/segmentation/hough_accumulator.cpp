#include "segmentation/hough_accumulator.h"

#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "common/error.h"

namespace rovis::segmentation {

HoughAccumulator::HoughAccumulator(cv::Size image) : size_(image) {
  if (image.width <= 0 || image.height <= 0)
    throw Error(ErrorCode::kBadArgument, "Hough accumulator: empty image");
  // The arithmetic of OpenCV's standard Hough transform with rho = 1 px and theta = 1 degree:
  // the step is a float, the angle table is accumulated in float.
  theta_ = static_cast<float>(CV_PI / 180.0);
  num_angle_ = cvRound(CV_PI / theta_);
  num_rho_ = cvRound(((image.width + image.height) * 2 + 1) / 1.0f);
  sin_.resize(num_angle_);
  cos_.resize(num_angle_);
  float ang = 0.0f;
  for (int n = 0; n < num_angle_; ang += theta_, ++n) {
    sin_[n] = static_cast<float>(std::sin(static_cast<double>(ang)) * 1.0f);
    cos_[n] = static_cast<float>(std::cos(static_cast<double>(ang)) * 1.0f);
  }
  accum_.assign(static_cast<size_t>(num_angle_ + 2) * (num_rho_ + 2), 0);
  // Where rho index 0 of angle n lies (vote() adds cvRound(rho) to it).
  row_base_.resize(static_cast<size_t>(num_angle_));
  for (int n = 0; n < num_angle_; ++n)
    row_base_[static_cast<size_t>(n)] = (n + 1) * (num_rho_ + 2) + 1 + (num_rho_ - 1) / 2;
}

void HoughAccumulator::clear() { std::fill(accum_.begin(), accum_.end(), 0); }

void HoughAccumulator::vote(int x, int y, int sign) {
  int* a = accum_.data();
  int n = 0;
#if defined(__SSE2__)
  // Four angles at a time: the same single-precision products and sum, rounded to nearest as
  // cvRound does (_mm_cvtps_epi32); the four additions one by one.
  const __m128 fx = _mm_set1_ps(static_cast<float>(x)), fy = _mm_set1_ps(static_cast<float>(y));
  alignas(16) int e[4];
  for (; n + 4 <= num_angle_; n += 4) {
    const __m128 v = _mm_add_ps(_mm_mul_ps(fx, _mm_loadu_ps(&cos_[static_cast<size_t>(n)])),
                                _mm_mul_ps(fy, _mm_loadu_ps(&sin_[static_cast<size_t>(n)])));
    _mm_store_si128(
        reinterpret_cast<__m128i*>(e),
        _mm_add_epi32(_mm_cvtps_epi32(v), _mm_loadu_si128(reinterpret_cast<const __m128i*>(
                                              &row_base_[static_cast<size_t>(n)]))));
    a[e[0]] += sign;
    a[e[1]] += sign;
    a[e[2]] += sign;
    a[e[3]] += sign;
  }
#endif
  for (; n < num_angle_; ++n) {
    const float v = static_cast<float>(x) * cos_[n] + static_cast<float>(y) * sin_[n];
    a[row_base_[static_cast<size_t>(n)] + cvRound(v)] += sign;
  }
}

void HoughAccumulator::update(const cv::Mat& old_edges, const cv::Mat& new_edges) {
  CV_Assert(old_edges.size() == size_ && new_edges.size() == size_);
  for (int y = 0; y < size_.height; ++y) {
    const uchar* o = old_edges.ptr<uchar>(y);
    const uchar* e = new_edges.ptr<uchar>(y);
    for (int x = 0; x < size_.width; ++x) {
      const bool was = o[x] != 0, is = e[x] != 0;
      if (was != is) vote(x, y, is ? 1 : -1);
    }
  }
}

void HoughAccumulator::add(const cv::Mat& edges) {
  if (edges.size() != size_ || edges.type() != CV_8UC1)
    throw Error(ErrorCode::kBadArgument, "Hough accumulator: edges must be CV_8U of its size");
  for (int y = 0; y < size_.height; ++y) {
    const uchar* e = edges.ptr<uchar>(y);
    for (int x = 0; x < size_.width; ++x)
      if (e[x]) vote(x, y, 1);
  }
}

std::vector<cv::Vec3f> HoughAccumulator::maxima(int min_votes, size_t max_count) const {
  const int stride = num_rho_ + 2;
  const int* a = accum_.data();
  std::vector<int> idx;
  // cv::HoughLines' local-maximum rule (stage 2 of HoughLinesStandard). Its order is by votes,
  // then by cell index, so the scan may run along memory (angle by angle) instead of its own.
  for (int n = 0; n < num_angle_; ++n) {
    const int row = (n + 1) * stride + 1;
    int r = 0;
#if defined(__SSE2__)
    // Four cells at a time past those with too few votes (most of them above low thresholds).
    const __m128i floor_votes = _mm_set1_epi32(min_votes);
    // The local-maximum rule four cells at a time: v > floor, v > left, v >= right, v > above,
    // v >= below (as v > neighbour - 1 for the integer votes).
    const __m128i one = _mm_set1_epi32(1);
    for (; r + 4 <= num_rho_; r += 4) {
      const int* c = a + row + r;
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c));
      __m128i m = _mm_cmpgt_epi32(v, floor_votes);
      if (_mm_movemask_epi8(m) == 0) continue;
      m = _mm_and_si128(
          m, _mm_cmpgt_epi32(v, _mm_loadu_si128(reinterpret_cast<const __m128i*>(c - 1))));
      m = _mm_and_si128(
          m, _mm_cmpgt_epi32(
                 v, _mm_sub_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c + 1)), one)));
      m = _mm_and_si128(
          m, _mm_cmpgt_epi32(v, _mm_loadu_si128(reinterpret_cast<const __m128i*>(c - stride))));
      m = _mm_and_si128(
          m, _mm_cmpgt_epi32(
                 v, _mm_sub_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c + stride)),
                                  one)));
      int bits = _mm_movemask_ps(_mm_castsi128_ps(m));
      while (bits) {
        idx.push_back(row + r + __builtin_ctz(static_cast<unsigned>(bits)));
        bits &= bits - 1;
      }
    }
#endif
    for (; r < num_rho_; ++r) {
      const int base = row + r;
      const int v = a[base];
      if (v > min_votes && v > a[base - 1] && v >= a[base + 1] && v > a[base - stride] &&
          v >= a[base + stride])
        idx.push_back(base);
    }
  }
  const auto stronger = [a](int l1, int l2) {
    return a[l1] > a[l2] || (a[l1] == a[l2] && l1 < l2);
  };
  if (idx.size() > max_count) {
    std::nth_element(idx.begin(), idx.begin() + static_cast<long>(max_count), idx.end(), stronger);
    idx.resize(max_count);
  }
  std::sort(idx.begin(), idx.end(), stronger);
  std::vector<cv::Vec3f> out;
  out.reserve(idx.size());
  const double scale = 1.0 / stride;
  for (int i : idx) {
    const int n = cvFloor(i * scale) - 1;
    const int r = i - (n + 1) * stride - 1;
    const float rho = (static_cast<float>(r) - (num_rho_ - 1) * 0.5f) * 1.0f;
    const float angle = 0.0f + static_cast<float>(n) * theta_;
    out.emplace_back(rho, angle, static_cast<float>(a[i]));
  }
  return out;
}

}  // namespace rovis::segmentation
