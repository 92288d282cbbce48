// The quality measure y (paper Eq. 10) and the fast surface.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "control/quality_measure.h"
#include "control/quality_surface.h"
#include "../../support/surface_scenes.h"

using namespace rovis;
using namespace rovis::control;

namespace {

// Edge pixels of the axis-aligned rectangle [x0, x1] x [y0, y1].
cv::Mat rectangleEdges(cv::Size size, int x0, int y0, int x1, int y1) {
  cv::Mat e = cv::Mat::zeros(size, CV_8U);
  cv::rectangle(e, {x0, y0}, {x1, y1}, cv::Scalar(255), 1);
  return e;
}

const float kHalfPi = static_cast<float>(CV_PI / 2);

}  // namespace

TEST(QualityMeasure, OneRectangleCoversItsPerimeter) {
  const cv::Mat e = rectangleEdges({200, 150}, 50, 40, 150, 100);
  const std::vector<cv::Vec3f> lines = {{50, 0, 61}, {150, 0, 61}, {40, kHalfPi, 101}, {100, kHalfPi, 101}};
  const Quality q = qualityOf(e, lines, 30000.0);
  EXPECT_EQ(q.lines, 4);
  EXPECT_EQ(q.candidates, 1);
  // Vertical sides: y = 40..100 (61 steps), horizontal ones: x = 50..150 (101 steps).
  EXPECT_EQ(q.covered, 2 * 61 + 2 * 101);
  EXPECT_DOUBLE_EQ(q.y, std::exp(-4.0 / 100) * 324.0 / 30000.0);
}

TEST(QualityMeasure, AnInnerLineAddsTwoCandidates) {
  const cv::Mat e = rectangleEdges({200, 150}, 50, 40, 150, 100);
  // x = 100 has no edge of its own: it covers only the two pixels where it crosses the
  // horizontal sides; each half rectangle has 61 + 2 + 2 * 51 = 165.
  const std::vector<cv::Vec3f> lines = {{50, 0, 61}, {150, 0, 61}, {100, 0, 2}, {40, kHalfPi, 101}, {100, kHalfPi, 101}};
  const Quality q = qualityOf(e, lines, 30000.0);
  EXPECT_EQ(q.candidates, 3);
  EXPECT_EQ(q.covered, 324 + 165 + 165);
  EXPECT_DOUBLE_EQ(q.y, std::exp(-5.0 / 100) * 654.0 / 30000.0);
}

TEST(QualityMeasure, DecaysWithTheNumberOfLinesAndVanishesAboveNmax) {
  const cv::Mat e = rectangleEdges({200, 150}, 50, 40, 150, 100);
  std::vector<cv::Vec3f> lines = {{50, 0, 61}, {150, 0, 61}, {40, kHalfPi, 101}, {100, kHalfPi, 101}};
  QualityOptions o;
  o.n_max = 10;
  const double y4 = qualityOf(e, lines, 30000.0, o).y;
  // Lines at 45 degrees form no candidate with the others but count in N.
  for (int k = 0; k < 6; ++k) lines.push_back({static_cast<float>(10 + 20 * k), static_cast<float>(CV_PI / 4), 3});
  const Quality q10 = qualityOf(e, lines, 30000.0, o);
  EXPECT_EQ(q10.candidates, 1);
  EXPECT_LT(q10.y, y4);  // the text's reading: y decays as N grows
  EXPECT_DOUBLE_EQ(q10.y, std::exp(-1.0) * 324.0 / 30000.0);
  lines.push_back({5, static_cast<float>(CV_PI / 4), 3});
  EXPECT_EQ(qualityOf(e, lines, 30000.0, o).y, 0.0);  // N = 11 > N_max
}

TEST(QualityMeasure, ToleranceAndCornersDecideWhatIsACandidate) {
  const cv::Mat e = rectangleEdges({200, 150}, 50, 40, 150, 100);
  const float tilt = static_cast<float>(15 * CV_PI / 180);  // 15 degrees off: not parallel
  std::vector<cv::Vec3f> lines = {{50, 0, 61}, {150, tilt, 10}, {40, kHalfPi, 101}, {100, kHalfPi, 101}};
  EXPECT_EQ(qualityOf(e, lines, 30000.0).candidates, 0);
  // A corner outside the ROI: the right side beyond the image.
  lines = {{50, 0, 61}, {250, 0, 0}, {40, kHalfPi, 101}, {100, kHalfPi, 101}};
  EXPECT_EQ(qualityOf(e, lines, 30000.0).candidates, 0);
}

TEST(QualityMeasure, BadInputIsRejected) {
  const cv::Mat e = rectangleEdges({200, 150}, 50, 40, 150, 100);
  QualityOptions o;
  o.n_max = 0;
  EXPECT_THROW(qualityOf(e, {}, 100.0, o), Error);
  EXPECT_THROW(qualityOf(cv::Mat(), {}, 100.0), Error);
  EXPECT_THROW(qualityOf(e, {}, 0.0), Error);
  EXPECT_THROW(qualityOf(cv::Mat::zeros(10, 10, CV_32F), {}, 100.0), Error);
  SurfaceGrid g;
  g.th_max = 300;
  EXPECT_THROW(g.check(), Error);
  g = {};
  g.thg_step = 0;
  EXPECT_THROW(g.check(), Error);
}

class SceneSurface : public ::testing::TestWithParam<std::pair<int, double>> {};

// The fast surface equals the naive one (cv::Canny + cv::HoughLines per point) exactly, on
// simulated desks at several illuminations; a coarse grid keeps the naive loop short.
TEST_P(SceneSurface, FastEqualsNaivePointForPoint) {
  const auto [seed, lux] = GetParam();
  const SurfaceInput in = test::deskSurfaceInput(seed, lux);
  SurfaceGrid g;
  g.th_min = 9;
  g.th_step = 17;
  g.thg_min = 4;
  g.thg_step = 8;
  const QualitySurface naive = naiveSurface(in, g);
  const QualitySurface fast = fastSurface(in, g);
  int nonzero = 0;
  for (int j = 0; j < g.thgCount(); ++j)
    for (int i = 0; i < g.thCount(); ++i) {
      ASSERT_EQ(fast.lines.at<int>(j, i), naive.lines.at<int>(j, i)) << "T_H " << g.th(i) << " T_HG " << g.thg(j);
      ASSERT_EQ(fast.y.at<double>(j, i), naive.y.at<double>(j, i)) << "T_H " << g.th(i) << " T_HG " << g.thg(j);
      nonzero += naive.y.at<double>(j, i) > 0;
    }
  EXPECT_GT(nonzero, 5);  // the comparison covers the interesting part of the surface
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneSurface,
                         ::testing::Values(std::make_pair(1, 500.0), std::make_pair(5, 40.0),
                                           std::make_pair(12, 1200.0)));
