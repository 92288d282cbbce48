// The explain-away's pruning (the bound of aligned votes minus claims, the cells known to be no
// line) only saves walks: with it and without it every maximum gets the same own evidence, on
// fresh edges and on edges reached by removing pixels.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "control/quality_surface.h"
#include "segmentation/boundary_segmentation.h"
#include "segmentation/line_explainer.h"
#include "../../support/surface_scenes.h"

using namespace rovis;
using namespace rovis::control;

// The bound's cells are updated four at a time (SSE2) or eight (AVX2, where the CPU has it):
// both must keep it a bound. Without AVX2 on the CPU both runs take the SSE2 code.
class PruningBound : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override { previous_ = segmentation::LineExplainer::allowAvx2(GetParam()); }
  void TearDown() override { segmentation::LineExplainer::allowAvx2(previous_); }
  bool previous_ = true;
};

INSTANTIATE_TEST_SUITE_P(LineExplainer, PruningBound, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? "Avx2" : "Sse2";
                         });

TEST_P(PruningBound, NeverChangesAMaximumsEvidence) {
  for (const auto& [seed, lux] :
       {std::make_pair(1, 500.0), std::make_pair(5, 40.0), std::make_pair(12, 1200.0)}) {
    const SurfaceInput in = test::deskSurfaceInput(seed, lux);
    std::optional<segmentation::LineExplainer> pruned, full;
    int lines = 0, maxima = 0;
    cv::Mat previous;
    // Low T_H first (texture everywhere, most claims), then the next columns incrementally: the
    // pruned explainer by the pixels that leave (what the fast surface does; it keeps the cells
    // known to be no line), the other afresh.
    for (const int th : {12, 13, 40, 70}) {
      const cv::Mat edges = surfaceEdges(in, th);
      if (pruned) {
        std::vector<int> leaving;
        for (int y = 0; y < edges.rows; ++y)
          for (int x = 0; x < edges.cols; ++x)
            if (previous.at<uchar>(y, x) && !edges.at<uchar>(y, x))
              leaving.push_back(y * edges.cols + x);
        ASSERT_EQ(cv::countNonZero(edges & ~previous), 0) << "the edge maps must be nested";
        pruned->resetRemoving(edges, leaving.data(), leaving.data() + leaving.size());
        full.emplace(edges, in.dx, in.dy, in.boundary, false);
      } else {
        pruned.emplace(edges, in.dx, in.dy, in.boundary, true);
        full.emplace(edges, in.dx, in.dy, in.boundary, false);
      }
      std::vector<cv::Vec3f> raw;
      cv::HoughLines(edges, raw, 1, CV_PI / 180, in.boundary.min_line_px);
      if (raw.size() > static_cast<size_t>(in.boundary.max_maxima))
        raw.resize(static_cast<size_t>(in.boundary.max_maxima));
      for (const auto& m : raw) {
        const int a = pruned->explain(m), b = full->explain(m);
        ASSERT_EQ(a, b) << "scene " << seed << " T_H " << th << " maximum (" << m[0] << ", " << m[1]
                        << ", " << m[2] << ")";
        lines += a > 0;
      }
      maxima += static_cast<int>(raw.size());
      previous = edges;
    }
    EXPECT_GT(lines, 20) << "scene " << seed;  // the comparison covers claims, not only dismissals
    EXPECT_GT(maxima, 1000) << "scene " << seed;
  }
}

TEST(LineExplainer, RemovingPixelsNeedsEdgesOfTheSameSize) {
  const cv::Mat d = cv::Mat::zeros(20, 30, CV_16S), edges = cv::Mat::zeros(20, 30, CV_8U);
  segmentation::LineExplainer ex(edges, d, d, segmentation::BoundaryOptions{});
  const int none = 0;
  EXPECT_THROW(ex.resetRemoving(cv::Mat::zeros(21, 30, CV_8U), &none, &none), Error);
  EXPECT_THROW(ex.resetRemoving(cv::Mat::zeros(20, 30, CV_16S), &none, &none), Error);
  EXPECT_NO_THROW(ex.resetRemoving(edges, &none, &none));
}
