// Rendering: exposure and noise versus illumination, the marker, book borders, determinism.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/stereo_calibration.h"
#include "common/error.h"
#include "sim/desk_scene.h"

namespace rovis::sim {
namespace {

cv::Mat gray(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

cv::Mat deskMask(const Scene& s, const RigOptions& rig) {
  const auto calib = rigCalibration(rig);
  const DeskLayout& d = s.desk;
  std::vector<cv::Point> poly;
  for (const cv::Vec3d& X :
       {cv::Vec3d(d.x_far, d.y_left, d.top_z), cv::Vec3d(d.x_far, d.y_right, d.top_z),
        cv::Vec3d(d.x_near, d.y_right, d.top_z), cv::Vec3d(d.x_near, d.y_left, d.top_z)}) {
    const cv::Point2d p = camera::StereoCalibration::project(calib.P_L, X);
    poly.emplace_back(cvRound(p.x), cvRound(p.y));
  }
  cv::Mat m = cv::Mat::zeros(rig.image_size, CV_8U);
  cv::fillConvexPoly(m, poly, cv::Scalar(255));
  return m;
}

// The 500 lx render of one generated scene, shared by several tests.
const StereoRender& reference() {
  static const StereoRender r = renderStereo(generateScene(7), RigOptions{}, Illumination{});
  return r;
}

TEST(SimRender, OutputFormat) {
  const StereoRender& r = reference();
  EXPECT_EQ(r.left.type(), CV_8UC3);
  EXPECT_EQ(r.right.type(), CV_8UC3);
  EXPECT_EQ(r.left.size(), cv::Size(1024, 768));
  EXPECT_EQ(r.right.size(), cv::Size(1024, 768));
}

// DeskLayout::plain_top: the same scene on a plain laminate top has far less structure on the
// desk above the sensor noise's scale (the grain's; only the objects' borders remain).
TEST(SimRender, APlainDeskTopHasNoGrain) {
  Scene wood = generateScene(7);
  wood.objects.clear();  // the desk alone (and its marker)
  wood.desk.draw_marker = false;
  Scene plain = wood;
  plain.desk.plain_top = true;
  const cv::Mat a = gray(renderStereo(wood, RigOptions{}, Illumination{}).left);
  const cv::Mat b = gray(renderStereo(plain, RigOptions{}, Illumination{}).left);
  const cv::Mat mask = deskMask(wood, RigOptions{});
  auto step = [&](const cv::Mat& g) {
    cv::Mat s, dy;
    cv::GaussianBlur(g, s, {0, 0}, 2.0);
    cv::Sobel(s, dy, CV_32F, 0, 1, 1);  // across the grain, which runs along the desk's width
    return cv::mean(cv::abs(dy), mask)[0];
  };
  EXPECT_LT(step(b), 0.5 * step(a));
}

TEST(SimRender, DeskBrightnessGrowsWithLux) {
  const Scene s = generateScene(11);
  const RigOptions rig;
  const cv::Mat mask = deskMask(s, rig);
  double prev = -1;
  for (double lux : {15.0, 100.0, 500.0, 1200.0}) {
    Illumination light;
    light.lux = lux;
    light.daylight_fraction = 0.3;
    const StereoRender r = renderStereo(s, rig, light);
    const double mean = cv::mean(gray(r.left), mask)[0];
    EXPECT_GT(mean, prev + 5) << lux << " lx";
    if (lux == 15.0) {
      EXPECT_LT(mean, 70) << "dim";
    }
    if (lux == 500.0) {
      EXPECT_GT(mean, 90);
      EXPECT_LT(mean, 190);
    }
    prev = mean;
  }
}

TEST(SimRender, PagesSaturateInBrightLight) {
  Scene s;  // one A4 sheet in the middle of the desk
  DeskObject sheet;
  sheet.kind = ObjectKind::kSheet;
  sheet.centre = {0.7, 0.0};
  sheet.length_m = 0.297;
  sheet.width_m = 0.21;
  sheet.height_m = 0.0003;
  s.objects.push_back(sheet);
  RigOptions rig;
  const auto calib = rigCalibration(rig);
  const cv::Point2d c = camera::StereoCalibration::project(calib.P_L, {0.7, 0.0, 0.0003});
  Illumination light;
  light.lux = 1200;
  const StereoRender r = renderStereo(s, rig, light);
  // The paper's margin near a corner of the text block: white paper, saturated.
  const cv::Mat g = gray(r.left);
  int saturated = 0;
  for (int dy = -40; dy <= 40; ++dy)
    for (int dx = -40; dx <= 40; ++dx)
      saturated += g.at<uchar>(cvRound(c.y) + dy, cvRound(c.x) + dx) >= 250;
  EXPECT_GT(saturated, 81 * 81 / 3);
}

TEST(SimRender, RelativeNoiseGrowsAsLightFalls) {
  // Desk only; the difference of two noise seeds removes the texture.
  Scene s;
  RigOptions rig;
  rig.image_size = {512, 384};
  rig.focal_px = 410;
  const auto calib = rigCalibration(rig);
  const cv::Point2d c = camera::StereoCalibration::project(calib.P_L, {0.8, -0.15, 0.0});
  const cv::Rect patch(cvRound(c.x) - 20, cvRound(c.y) - 20, 40, 40);
  CameraSettings cs;
  double prev = 1e9;
  std::vector<double> rel;
  for (double lux : {15.0, 100.0, 500.0}) {
    Illumination light;
    light.lux = lux;
    cv::Mat lin[2];
    for (int k = 0; k < 2; ++k) {
      const StereoRender r = renderStereo(s, rig, light, cs, 100 + k);
      cv::Mat g;
      gray(r.left)(patch).convertTo(g, CV_64F, 1.0 / 255);
      cv::pow(g, 1.0 / cs.gamma, lin[k]);
    }
    cv::Scalar mean, sd;
    cv::meanStdDev(lin[0] - lin[1], mean, sd);
    const double r = sd[0] / std::sqrt(2.0) / cv::mean(lin[0] + lin[1])[0] * 2.0;
    EXPECT_LT(r, prev) << lux << " lx";
    rel.push_back(r);
    prev = r;
  }
  // Shot noise: sqrt(500 / 15) = 5.8 times more relative noise at 15 lx, more with read noise.
  EXPECT_GT(rel[0] / rel[2], 4.0);
  EXPECT_LT(rel[0] / rel[2], 10.0);
}

TEST(SimRender, MarkerIsDetectedAtTruthCorners) {
  const StereoRender& r = reference();
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  for (int cam = 0; cam < 2; ++cam) {
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(gray(cam == 0 ? r.left : r.right), dict, corners, ids, params);
    ASSERT_EQ(ids.size(), 1u) << "camera " << cam;
    EXPECT_EQ(ids[0], 0);
    const auto& truth = cam == 0 ? r.truth.marker_left : r.truth.marker_right;
    for (int k = 0; k < 4; ++k)
      EXPECT_LT(cv::norm(cv::Point2d(corners[0][k]) - truth[k]), 1.0)
          << "camera " << cam << " corner " << k;
  }
}

TEST(SimRender, MarkerIsDetectedThroughLensDistortion) {
  RigOptions rig;
  rig.k1 = -0.12;
  const StereoRender r = renderStereo(generateScene(7), rig, Illumination{});
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(gray(r.left), dict, corners, ids, params);
  ASSERT_EQ(ids.size(), 1u);
  for (int k = 0; k < 4; ++k)
    EXPECT_LT(cv::norm(cv::Point2d(corners[0][k]) - r.truth.marker_left[k]), 1.0) << k;
}

// Gradient profile across the truth edge at its midpoint: the largest of the three colour
// channels' steps (grey levels per pixel), averaged over a few samples along the edge against
// texture and noise. Returns the offset of the strongest gradient within 1.25 px of the truth
// line and its size. The search is narrow on purpose: covers carry inner frames a few pixels
// inside the border by design, and the far side of a visible side face is another edge.
std::pair<double, double> edgeProfile(const cv::Mat& bgr, cv::Point2d a, cv::Point2d b) {
  const cv::Point2d m = 0.5 * (a + b), t = (b - a) / cv::norm(b - a), n(-t.y, t.x);
  cv::Mat img;
  bgr.convertTo(img, CV_32FC3);
  auto grad = [&](double s) {
    cv::Vec3d d(0, 0, 0);
    for (double u = -3; u <= 3; u += 1.5) {
      cv::Mat p1, p2;
      cv::getRectSubPix(img, {1, 1}, cv::Point2f(m + n * (s + 0.5) + t * u), p1);
      cv::getRectSubPix(img, {1, 1}, cv::Point2f(m + n * (s - 0.5) + t * u), p2);
      d += cv::Vec3d(p1.at<cv::Vec3f>(0) - p2.at<cv::Vec3f>(0)) / 5.0;
    }
    return std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])});
  };
  double best = 0, where = 0;
  for (double s = -1.25; s <= 1.2501; s += 0.25) {
    const double v = grad(s);
    if (v > best) best = v, where = s;
  }
  return {where, best};
}

TEST(SimRender, BookBordersAreStrongEdgesAtTheTruth) {
  int edges = 0, good = 0;
  for (uint64_t seed : {7u, 21u, 33u, 40u}) {
    const StereoRender r =
        seed == 7 ? reference() : renderStereo(generateScene(seed), RigOptions{}, Illumination{});
    for (const BookTruth& b : r.truth.books) {
      if (b.occluded_left > 0.01) continue;
      for (int k = 0; k < 4; ++k) {
        const auto [off, grad] =
            edgeProfile(r.left, b.corners_left[k], b.corners_left[(k + 1) % 4]);
        ++edges;
        // A peak inside the window (not at its rim) and a clear step.
        const bool ok = std::abs(off) <= 1.0 && grad >= 8.0;
        good += ok;
        if (!ok)
          std::printf("seed %d book %d edge %d: offset %.2f px, gradient %.1f\n", int(seed), b.id,
                      k, off, grad);
      }
    }
  }
  ASSERT_GE(edges, 16);
  EXPECT_GE(good, 0.85 * edges);
}

TEST(SimRender, DeterministicForSeedsAndIndependentNoise) {
  const Scene s = generateScene(7);
  const StereoRender& a = reference();
  const StereoRender b = renderStereo(s, RigOptions{}, Illumination{});
  EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_INF), 0.0);
  const StereoRender c = renderStereo(s, RigOptions{}, Illumination{}, CameraSettings{}, 2);
  EXPECT_GT(cv::norm(a.left, c.left, cv::NORM_L1), 0.0);
  // Same truth whatever the noise.
  ASSERT_EQ(a.truth.books.size(), c.truth.books.size());
  for (size_t i = 0; i < a.truth.books.size(); ++i)
    EXPECT_EQ(a.truth.books[i].corners_left, c.truth.books[i].corners_left);
  // A different scene gives a different picture.
  const StereoRender d = renderStereo(generateScene(8), RigOptions{}, Illumination{});
  EXPECT_GT(cv::norm(a.left, d.left, cv::NORM_L1) / a.left.total(), 5.0);
}

TEST(SimRender, BadSettingsThrow) {
  const Scene s = generateScene(1);
  Illumination light;
  light.lux = 0.5;
  EXPECT_THROW(renderStereo(s, RigOptions{}, light), Error);
  light = {};
  light.daylight_fraction = 1.5;
  EXPECT_THROW(renderStereo(s, RigOptions{}, light), Error);
  CameraSettings cs;
  cs.supersampling = 0;
  EXPECT_THROW(renderStereo(s, RigOptions{}, Illumination{}, cs), Error);
  Scene bad = s;
  bad.objects.at(0).length_m = -1;
  EXPECT_THROW(renderStereo(bad, RigOptions{}, Illumination{}), Error);
}

TEST(SimRender, PairRendersFastEnough) {
  // Not a benchmark (see bench/): a guard against an accidental order-of-magnitude slowdown.
  const Scene s = generateScene(9);
  renderStereo(s, RigOptions{}, Illumination{});
  const auto t0 = std::chrono::steady_clock::now();
  renderStereo(s, RigOptions{}, Illumination{});
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("render_pair_ms", static_cast<int>(ms));
  std::printf("1024x768 stereo pair rendered in %.0f ms\n", ms);
  EXPECT_LT(ms, 5000.0);
}

// ROVIS_SIM_PREVIEW_DIR=/tmp/sim_preview build/tests/rovis_sim_test --gtest_filter=*Preview*
// writes one scene at 15, 500 and 1200 lx for looking at; skipped otherwise.
TEST(SimRender, WritesPreviewWhenAsked) {
  const char* dir = std::getenv("ROVIS_SIM_PREVIEW_DIR");
  if (!dir) GTEST_SKIP() << "set ROVIS_SIM_PREVIEW_DIR to write preview images";
  const Scene s = generateScene(150);
  for (double lux : {15.0, 500.0, 1200.0}) {
    Illumination light;
    light.lux = lux;
    light.daylight_fraction = 0.3;
    const StereoRender r = renderStereo(s, RigOptions{}, light);
    const std::string base = std::string(dir) + "/desk_" + std::to_string(int(lux)) + "lx_";
    ASSERT_TRUE(cv::imwrite(base + "left.png", r.left));
    ASSERT_TRUE(cv::imwrite(base + "right.png", r.right));
    writeTruthJson(r.truth, base + "truth.json");
  }
}

}  // namespace
}  // namespace rovis::sim
