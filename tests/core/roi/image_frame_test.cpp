#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "roi/image_frame.h"
#include "segmentation/boundary_segmentation.h"
#include "sim/desk_scene.h"

namespace rovis::roi {
namespace {

cv::Mat simGrey(int seed, double lux) {
  sim::Illumination light;
  light.lux = lux;
  return segmentation::toGrey(sim::renderStereo(sim::generateScene(seed), {}, light, {}, seed).left);
}

// A black frame as a camera delivers it: dark noise (0..10), not exact zeros.
cv::Mat framed(cv::Mat grey, int top, int bottom, int left, int right) {
  cv::Mat noise(grey.size(), CV_8U);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 11);
  const cv::Rect inner(left, top, grey.cols - left - right, grey.rows - top - bottom);
  cv::Mat out = noise.clone();
  grey(inner).copyTo(out(inner));
  return out;
}

TEST(ImageFrame, NoFrameOnSimulatedViewsFromDarkToBright) {
  for (double lux : {15.0, 60.0, 500.0, 1200.0}) {
    const cv::Mat g = simGrey(3, lux);
    EXPECT_EQ(contentArea(g), cv::Rect(0, 0, g.cols, g.rows)) << lux << " lx";
  }
}

TEST(ImageFrame, TrimsADarkFrameAndItsBlend) {
  const cv::Mat g = framed(simGrey(3, 500), 5, 1, 3, 8);
  const FrameOptions o;
  EXPECT_EQ(contentArea(g, o), cv::Rect(3 + o.blend_px, 5 + o.blend_px, g.cols - 3 - 8 - 2 * o.blend_px,
                                        g.rows - 5 - 1 - 2 * o.blend_px));
  FrameOptions off;
  off.enabled = false;
  EXPECT_EQ(contentArea(g, off), cv::Rect(0, 0, g.cols, g.rows));
}

TEST(ImageFrame, AtMostTheGivenFractionPerSide) {
  const cv::Mat black(100, 200, CV_8U, cv::Scalar(0));
  const cv::Rect c = contentArea(black);  // all frame: 10 % per side, then the blend
  EXPECT_EQ(c, cv::Rect(20 + 2, 10 + 2, 200 - 44, 100 - 24));
}

TEST(ImageFrame, ADarkSceneIsNotAFrame) {
  // A dim image whose edge rows are as dark as the rest: the level follows the median.
  cv::Mat g(120, 160, CV_8U);
  cv::RNG rng(3);
  rng.fill(g, cv::RNG::UNIFORM, 4, 16);
  EXPECT_EQ(contentArea(g), cv::Rect(0, 0, 160, 120));
}

TEST(ImageFrame, BadInputIsAnError) {
  EXPECT_THROW(contentArea(cv::Mat()), Error);
  EXPECT_THROW(contentArea(cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(0))), Error);
  FrameOptions o;
  o.max_fraction = 0.7;
  EXPECT_THROW(contentArea(cv::Mat(10, 10, CV_8U, cv::Scalar(0)), o), Error);
}

}  // namespace
}  // namespace rovis::roi
