// NestedCanny: every edge map equals cv::Canny's on the same derivatives, pixel for pixel.
#include <optional>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "control/nested_canny.h"
#include "control/quality_surface.h"
#include "../../support/surface_scenes.h"

using namespace rovis;
using namespace rovis::control;

namespace {

cv::Mat reference(const cv::Mat& dx, const cv::Mat& dy, const cv::Mat& mask, double ratio, int high) {
  cv::Mat e;
  cv::Canny(dx, dy, e, ratio * high, high, true);
  if (!mask.empty()) e.setTo(0, mask == 0);
  return e;
}

// Compares every level with cv::Canny and checks the leaving lists against the maps.
void expectEqualsCanny(const cv::Mat& dx, const cv::Mat& dy, const cv::Mat& mask, double ratio,
                       const std::vector<int>& highs, const std::string& what) {
  const NestedCanny nc(dx, dy, mask, ratio, highs);
  ASSERT_EQ(nc.count(), highs.size());
  cv::Mat mine, next;
  size_t nonempty = 0;
  for (size_t i = 0; i < highs.size(); ++i) {
    const cv::Mat ref = reference(dx, dy, mask, ratio, highs[i]);
    nc.edges(i, &mine);
    ASSERT_EQ(cv::norm(mine, ref, cv::NORM_INF), 0)
        << what << ": T_H " << highs[i] << ", " << cv::countNonZero(mine != ref) << " pixels differ";
    nonempty += cv::countNonZero(ref) > 0;
    // Leaving = edges here minus edges at the next threshold.
    cv::Mat left = mine.clone();
    if (i + 1 < highs.size()) {
      nc.edges(i + 1, &next);
      left.setTo(0, next);
    }
    ASSERT_EQ(nc.leavingEnd(i) - nc.leavingBegin(i), cv::countNonZero(left)) << what << ": T_H " << highs[i];
    for (const int* p = nc.leavingBegin(i); p != nc.leavingEnd(i); ++p)
      ASSERT_NE(left.ptr<uchar>(0)[*p], 0) << what << ": T_H " << highs[i];
  }
  EXPECT_GT(nonempty, highs.size() / 4) << what;  // the comparison is not of empty maps
}

std::vector<int> everyThreshold() {
  std::vector<int> h;
  for (int t = 0; t <= 255; ++t) h.push_back(t);
  return h;
}

}  // namespace

TEST(NestedCanny, EqualsCvCannyOnSimulatedDesksAtEveryThreshold) {
  for (const auto& [seed, lux] : {std::make_pair(1, 500.0), std::make_pair(5, 20.0), std::make_pair(12, 1200.0)}) {
    const SurfaceInput in = test::deskSurfaceInput(seed, lux);
    ASSERT_FALSE(in.mask.empty());
    expectEqualsCanny(in.dx, in.dy, in.mask, in.boundary.low_ratio, everyThreshold(),
                      "scene " + std::to_string(seed));
  }
}

TEST(NestedCanny, EqualsCvCannyOnNoiseAndStrongGradients) {
  std::mt19937 rng(3);
  // Noise (ties of magnitude everywhere), blurred noise (long ridges), and bars at full contrast
  // with gradients of several hundred.
  cv::Mat noise(97, 131, CV_8U);
  cv::randu(noise, 0, 256);
  cv::Mat blurred;
  cv::GaussianBlur(noise, blurred, {0, 0}, 1.5);
  cv::Mat bars = cv::Mat::zeros(80, 90, CV_8U);
  for (int k = 0; k < 12; ++k)
    cv::line(bars, {static_cast<int>(rng() % 90), static_cast<int>(rng() % 80)},
             {static_cast<int>(rng() % 90), static_cast<int>(rng() % 80)}, cv::Scalar(255), 1 + static_cast<int>(rng() % 3));
  int n = 0;
  for (const cv::Mat& img : {noise, blurred, bars}) {
    cv::Mat dx, dy;
    cv::Sobel(img, dx, CV_16S, 1, 0, 3);
    cv::Sobel(img, dy, CV_16S, 0, 1, 3);
    cv::Mat mask = cv::Mat::zeros(img.size(), CV_8U);
    cv::circle(mask, {img.cols / 2, img.rows / 2}, img.rows / 3, cv::Scalar(255), cv::FILLED);
    std::vector<int> some = {0, 1, 7, 7, 30, 100, 250, 600, 1100};
    expectEqualsCanny(dx, dy, cv::Mat(), 0.4, everyThreshold(), "image " + std::to_string(n));
    expectEqualsCanny(dx, dy, mask, 0.4, some, "masked image " + std::to_string(n));
    expectEqualsCanny(dx, dy, cv::Mat(), 0.7, some, "ratio 0.7, image " + std::to_string(n));
    ++n;
  }
}

TEST(NestedCanny, BadInputIsRejected) {
  const cv::Mat d = cv::Mat::zeros(10, 12, CV_16S);
  auto code = [](auto f) -> std::optional<ErrorCode> {
    try {
      f();
    } catch (const Error& e) {
      return e.code();
    }
    return std::nullopt;
  };
  EXPECT_EQ(code([&] { NestedCanny(d, cv::Mat::zeros(10, 12, CV_8U), {}, 0.4, {10}); }), ErrorCode::kBadArgument);
  EXPECT_EQ(code([&] { NestedCanny(d, cv::Mat::zeros(11, 12, CV_16S), {}, 0.4, {10}); }), ErrorCode::kBadArgument);
  EXPECT_EQ(code([&] { NestedCanny(d, d, cv::Mat::zeros(3, 3, CV_8U), 0.4, {10}); }), ErrorCode::kBadArgument);
  EXPECT_EQ(code([&] { NestedCanny(d, d, {}, 0.4, {20, 10}); }), ErrorCode::kBadArgument);
  EXPECT_EQ(code([&] { NestedCanny(d, d, {}, 0.4, {}); }), ErrorCode::kBadArgument);
  const NestedCanny ok(d, d, {}, 0.4, {5});
  cv::Mat e;
  EXPECT_EQ(code([&] { ok.edges(1, &e); }), ErrorCode::kBadArgument);
  ok.edges(0, &e);
  EXPECT_EQ(cv::countNonZero(e), 0);  // no gradient, no edges
}
