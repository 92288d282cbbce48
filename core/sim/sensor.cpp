// Camera model: lens distortion resampling and the image sensor (shot noise, read noise,
// full-well clipping, gamma encoding).
//
// Noise is Gaussian with sigma = sqrt(electrons + read_noise^2). Normal deviates come from a
// 65536-entry table of normal quantiles indexed by 16-bit slices of std::mt19937_64 draws:
// four deviates per draw, fully portable and about ten times faster than Box-Muller; the
// quantisation (tails cut at 4.3 sigma) is invisible after 8-bit encoding.
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "sim/internal.h"

namespace rovis::sim::detail {
namespace {

double invNormalCdf(double p) {
  // Acklam's rational approximation refined by one Halley step (|error| < 1e-12).
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double plow = 0.02425;
  double x;
  if (p < plow || p > 1 - plow) {
    const double q = std::sqrt(-2 * std::log(p < plow ? p : 1 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    if (p > 1 - plow) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * kPi) * std::exp(0.5 * x * x);
  return x - u / (1 + 0.5 * x * u);
}

const std::vector<float>& normalTable() {
  static const std::vector<float> table = [] {
    std::vector<double> t(65536);
    double ss = 0;
    for (int i = 0; i < 65536; ++i) {
      t[i] = invNormalCdf((i + 0.5) / 65536.0);
      ss += t[i] * t[i];
    }
    const double k = 1.0 / std::sqrt(ss / 65536.0);  // exactly unit variance
    std::vector<float> f(65536);
    for (int i = 0; i < 65536; ++i) f[i] = static_cast<float>(t[i] * k);
    return f;
  }();
  return table;
}

}  // namespace

cv::Mat applySensor(const cv::Mat& linear, const CameraSettings& cs, uint64_t seed) {
  CV_Assert(linear.type() == CV_32FC3 && linear.isContinuous());
  constexpr int kLevels = 1 << 16;
  std::vector<uchar> lut(kLevels + 1);
  for (int i = 0; i <= kLevels; ++i)
    lut[i] = cv::saturate_cast<uchar>(255.0 * std::pow(static_cast<double>(i) / kLevels, cs.gamma));
  const auto& nt = normalTable();
  std::mt19937_64 engine(splitmix64(seed));
  const float fw = static_cast<float>(cs.full_well_e);
  const float rn2 = static_cast<float>(cs.read_noise_e * cs.read_noise_e);
  const float to_index = kLevels / fw;
  cv::Mat out(linear.size(), CV_8UC3);
  const float* src = linear.ptr<float>();
  uchar* dst = out.ptr<uchar>();
  const size_t n = linear.total() * 3;
  uint64_t bits = 0;
  int left = 0;
  for (size_t i = 0; i < n; ++i) {
    float e = src[i] * fw;
    if (e < 0) e = 0;
    if (left == 0) {
      bits = engine();
      left = 4;
    }
    e += std::sqrt(e + rn2) * nt[bits & 0xFFFF];
    bits >>= 16;
    --left;
    e = std::clamp(e, 0.0f, fw);
    dst[i] = lut[static_cast<int>(e * to_index + 0.5f)];
  }
  return out;
}

std::shared_ptr<const DistortionMap> distortionMap(const PinholeCamera& cam) {
  using Key = std::tuple<double, double, double, double, int, int>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const DistortionMap>> cache;
  const Key key{cam.K(0, 0), cam.K(0, 2), cam.K(1, 2), cam.k1, cam.size.width, cam.size.height};
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  const int W = cam.size.width, H = cam.size.height;
  std::vector<cv::Point2f> delivered;
  delivered.reserve(static_cast<size_t>(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      delivered.emplace_back(static_cast<float>(x), static_cast<float>(y));
  std::vector<cv::Point2f> ideal;
  const cv::Mat K(cam.K), D = (cv::Mat_<double>(1, 5) << cam.k1, 0, 0, 0, 0);
  cv::undistortPoints(delivered, ideal, K, D, cv::noArray(), K,
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 40, 1e-10));
  float lo = 0, hi = 0;
  for (const auto& p : ideal) {
    lo = std::min({lo, p.x, p.y});
    hi = std::max({hi, p.x - (W - 1), p.y - (H - 1)});
  }
  auto m = std::make_shared<DistortionMap>();
  m->margin = static_cast<int>(std::ceil(std::max(-lo, hi))) + 2;
  m->map_x.create(H, W, CV_32F);
  m->map_y.create(H, W, CV_32F);
  for (int y = 0, i = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x, ++i) {
      m->map_x.at<float>(y, x) = ideal[i].x + m->margin;
      m->map_y.at<float>(y, x) = ideal[i].y + m->margin;
    }
  }
  std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() > 8) cache.clear();
  cache[key] = m;
  return m;
}

}  // namespace rovis::sim::detail
