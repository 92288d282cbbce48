// The exact Hough accumulator (cv::HoughLines' votes and maxima, kept between calls) that the
// chain's segmentation and the quality surface use.
#include "segmentation/hough_accumulator.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "../../support/desk_scenes.h"
#include "common/error.h"
#include "segmentation/boundary_segmentation.h"

namespace rovis::segmentation {
namespace {

TEST(HoughAccumulator, EqualsCvHoughLinesOnRandomEdges) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 4; ++trial) {
    cv::Mat e = cv::Mat::zeros(120 + 30 * trial, 170 - 20 * trial, CV_8U);
    for (int k = 0; k < 6; ++k)
      cv::line(e, {static_cast<int>(rng() % e.cols), static_cast<int>(rng() % e.rows)},
               {static_cast<int>(rng() % e.cols), static_cast<int>(rng() % e.rows)},
               cv::Scalar(255));
    for (int k = 0; k < 300; ++k) e.at<uchar>(rng() % e.rows, rng() % e.cols) = 255;
    HoughAccumulator acc(e.size());
    acc.update(cv::Mat::zeros(e.size(), CV_8U), e);
    for (int t : {0, 5, 20, 60}) {
      std::vector<cv::Vec3f> ref;
      cv::HoughLines(e, ref, 1, CV_PI / 180, t);
      const auto mine = acc.maxima(t);
      ASSERT_EQ(mine.size(), ref.size()) << "trial " << trial << " threshold " << t;
      for (size_t i = 0; i < ref.size(); ++i) EXPECT_EQ(mine[i], ref[i]) << i;
    }
    // Removing the pixels again leaves nothing.
    acc.update(e, cv::Mat::zeros(e.size(), CV_8U));
    EXPECT_TRUE(acc.maxima(0).empty());
  }
}

// On a simulated desk's Canny edges, as the segmentation sees them (thousands of edge pixels,
// maxima with equal votes): the same lines in the same order as cv::HoughLines.
TEST(HoughAccumulator, EqualsCvHoughLinesOnADesksEdges) {
  const sim::StereoRender r = test::renderDesk(3);
  const cv::Mat grey = toGrey(r.left);
  cv::Mat blurred, edges;
  cv::GaussianBlur(grey, blurred, cv::Size(), 1.0);
  cv::Canny(blurred, edges, 24, 60);
  ASSERT_GT(cv::countNonZero(edges), 10000);
  HoughAccumulator acc(edges.size());
  acc.add(edges);
  for (int t : {10, 30, 80}) {
    std::vector<cv::Vec3f> ref;
    cv::HoughLines(edges, ref, 1, CV_PI / 180, t);
    ASSERT_GT(ref.size(), 10u);
    const auto mine = acc.maxima(t);
    ASSERT_EQ(mine.size(), ref.size()) << "threshold " << t;
    for (size_t i = 0; i < ref.size(); ++i)
      ASSERT_EQ(mine[i], ref[i]) << "threshold " << t << ", " << i;
  }
}

TEST(HoughAccumulator, RejectsEdgesOfAnotherSizeOrType) {
  EXPECT_THROW(HoughAccumulator(cv::Size(0, 10)), Error);
  HoughAccumulator acc(cv::Size(40, 30));
  EXPECT_THROW(acc.add(cv::Mat::zeros(30, 41, CV_8U)), Error);
  EXPECT_THROW(acc.add(cv::Mat::zeros(30, 40, CV_16S)), Error);
  acc.add(cv::Mat::zeros(30, 40, CV_8U));
  EXPECT_TRUE(acc.maxima(0).empty());
}

}  // namespace
}  // namespace rovis::segmentation
