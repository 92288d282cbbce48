#pragma once
// The explain-away of Hough maxima (paper section III's lines, without side lobes and texture):
// used by the chain's houghLines() and, column by column, by the quality surface.
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

// GCC and Clang on x86-64: addToCells() uses AVX2 where the CPU has it (decided at run time).
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define ROVIS_EXPLAINER_AVX2 1
#else
#define ROVIS_EXPLAINER_AVX2 0
#endif

#include "segmentation/boundary_segmentation.h"

namespace rovis::segmentation {

// Explains edge pixels away, strongest Hough maximum first: a maximum's own evidence is its
// longest contiguous run (gaps up to max_gap_px; a pixel tilted within bridge_tol_deg bridges
// without counting) of edge pixels within 1 px whose gradient lies
// across it (alignment_tol_deg) and that no stronger line claimed with a gradient it explains as
// well; maxima with at most min_line_px votes, runs of at most min_line_px, and near-duplicates of
// a stronger line (merge_angle_deg, merge_distance_px), give 0; otherwise the maximum claims its
// pixels. This removes the side lobes of the accumulator (lines 1-2 degrees off a strong edge,
// crossing it, which collect tens of votes from its pixel staircase) and lines strung through text
// and wood grain, without merging nearby parallel borders. Nothing here depends on T_HG.
class LineExplainer {
 public:
  // edges, dx, dy: the ROI's Canny edges and derivatives (ROI coordinates). pruning = false
  // walks every maximum in full (no upper bound of its evidence): the same results, slower; for
  // the test that the bound never cuts a walk short.
  LineExplainer(const cv::Mat& edges, const cv::Mat& dx, const cv::Mat& dy,
                const BoundaryOptions& options, bool pruning = true);
  // Starts over on other edges of the same ROI (keeps the buffers; with the same derivatives,
  // only the pixels whose edge state changed are updated).
  void reset(const cv::Mat& edges, const cv::Mat& dx, const cv::Mat& dy);
  // The same as reset(edges, dx, dy) with the last derivatives, when `edges` are the last edges
  // minus the pixels at offsets [begin, end) (y * cols + x, each an edge of the last map): only
  // those pixels are visited. Throws rovis::Error(kBadArgument) before any reset or on another
  // size.
  void resetRemoving(const cv::Mat& edges, const int* begin, const int* end);
  // Own evidence of the next maximum (rho, theta, votes) in ROI coordinates; maxima must come
  // strongest first, in cv::HoughLines' order.
  int explain(const cv::Vec3f& maximum);
  // Whether explainers constructed from now on may use AVX2 where the CPU has it (default true;
  // false: the SSE2 code, the same results). Returns the previous setting. For tests of both.
  static bool allowAvx2(bool allow);
  // CV_32F, the edge pixels' gradient directions in [0, pi), NaN elsewhere.
  const cv::Mat& gradientAngles() const { return gang_; }

 private:
  cv::Mat edges_, claimed_, gang_;
  // Gradient directions in kDirections bins of 180 / kDirections degrees: per pixel its own bit
  // (none without an edge), and per pixel the bits of it and its neighbours above and below
  // (near_v_) or left and right (near_h_).
  static constexpr int kDirections = 8;
  cv::Mat dir_bits_, near_v_, near_h_;
  static uchar directionBit(float ga);
  uchar directionMask(double theta) const;    // the bins a walk at theta can count or bridge
  void nearRow(int y, int x_from, int x_to);  // near_v_, near_h_ of row y in [x_from, x_to)
  BoundaryOptions o_;
  std::vector<Line> claimers_;                             // ROI coordinates
  std::vector<std::array<cv::Point2d, 2>> claimer_spans_;  // ends of each one's longest run
  // claimers_ by angle, in buckets merge_angle_deg wide (at least 1 degree): a near-duplicate
  // lies in its own bucket or a neighbour (cyclically).
  std::vector<std::vector<int>> claimer_buckets_;
  double bucket_width_ = 1.0;
  int bucketOf(double theta) const;
  std::vector<cv::Point> own_;
  // Aligned-vote accumulator bounding the own evidence (see reset(); line_explainer_bound.cpp).
  bool pruning_ = true;
  bool bound_ready_ = false;
  int num_angle_ = 0, num_rho_ = 0;
  // int16: a cell counts pixels of one line through the ROI (< 32768), and half the memory
  // keeps the random access of claims in cache.
  // Per cell kParts counts side by side: the pixels in each part of the walk (the ROI cut into
  // kParts bands of columns for walks along rows, of rows for steep lines), so that a walk that
  // reaches a part knows how many countable pixels the rest of it can still have.
  std::vector<int16_t> aligned_;    // votes of the current edges
  std::vector<int16_t> bound_;      // aligned_ minus the votes claims took away
  static constexpr int kParts = 2;  // 4: as fast, 8: 10 % slower (fourteenth session)
  static_assert(kParts == 1 || kParts == 2 || kParts == 4 || kParts == 8,
                "kParts must be a power of two up to 8");
  static constexpr int kPartsLog2 = kParts == 1 ? 0 : kParts == 2 ? 1 : kParts == 4 ? 2 : 3;
  std::vector<uint8_t> steep_;            // per angle cell: its walks step in y
  std::vector<uint8_t> part_x_, part_y_;  // the part of each column and of each row
  int ext_offset_ = 0;                    // wrapped copies of the tables (see addToCells())
  std::vector<float> ext_theta_, ext_cos_, ext_sin_;
  std::vector<int> ext_row_;    // entry of rho index 0 of each cell's row ((row + offset) * kParts)
  std::vector<int> ext_steep_;  // -1 where the cell's walks are steep, else 0
  int dummy_cell_ = 0;          // entry past the cells (see addToCells())
  // Sizes the bound's tables for an ROI of cols x rows and clears aligned_ (reset()).
  void buildBoundTables(int cols, int rows);

  cv::Mat dx_, dy_;                      // what the angles were computed from
  std::vector<cv::Point> claimed_list_;  // pixels claimed since the last reset
  void unvote(const cv::Point& p, float owner);
  bool avx2_ = false;
  static bool avx2Usable();  // allowAvx2() and the CPU
#if ROVIS_EXPLAINER_AVX2
  int addToCellsEight(int16_t* table, int j0, int count, float ga, float limit, float fx, float fy,
                      int part_x, int part_y, int delta);
#endif
  void voteAligned(int x, int y, float ga, int sign);
  // Adds delta to the cells of table (aligned_ or bound_) that pixel (x, y) with gradient
  // direction ga votes for (within the alignment tolerance) and whose angle lies at least
  // `limit` from ga (-infinity: every one of them).
  void addToCells(int16_t* table, int x, int y, float ga, float limit, int delta);
  void startOver();  // forgets the claims and claimers
};

}  // namespace rovis::segmentation
