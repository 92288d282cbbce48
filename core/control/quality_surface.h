#pragma once
// The quality surface y(T_H, T_HG) of paper Fig. 10, computed two ways:
//
// - naiveSurface(): for every grid point cv::Canny and cv::HoughLines, the chain's explain-away
//   of the maxima (segmentation::LineExplainer: the lines the chain would use, uncapped), then
//   qualityOf(); the reference, and what a straightforward implementation costs;
// - fastSurface(): the same numbers using the structure of the problem: the gradients do not
//   depend on the thresholds (computed once), the Canny edges of every T_H column come from one
//   pass (nested_canny.h: the edge sets are nested as T_H grows), the Hough votes are kept and
//   only the pixels that leave the previous column's edge map vote again, the votes
//   do not depend on T_HG (one accumulator scan per column gives the maxima of every T_HG as a
//   prefix of the sorted list), the explain-away claims pixels independently of T_HG (one walk
//   per column, stopped once more than N_max lines are reached: a line is a line for every T_HG
//   below the smaller of its votes and its own evidence, so the line sets are nested), and the
//   candidates of a larger line set are those of the smaller plus the ones that use new lines.
// Both give identical values (integer sums; tested point for point).
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "common/image_roi.h"
#include "control/quality_measure.h"
#include "segmentation/boundary_segmentation.h"
#include "segmentation/hough_accumulator.h"
#include "segmentation/line_explainer.h"

namespace rovis::control {

// What the thresholds act on: the ROI's derivatives (as the chain computes them) and its mask.
struct SurfaceInput {
  cv::Mat dx, dy;     // CV_16S, ROI-sized
  cv::Mat mask;       // empty or CV_8U ROI-sized, non-zero = inside
  cv::Mat outside;    // mask == 0 (surfaceInput() fills it; computed when empty)
  double area = 0;    // A_ROI, pixels
  segmentation::BoundaryOptions boundary;  // low ratio (T_L = low_ratio T_H) and explain-away
};

// The lines the chain would use at T_HG on these edges (cv::HoughLines, then the explain-away;
// not capped at max_lines), as (rho, theta, votes) in ROI coordinates.
// angles (optional) receives the edge pixels' gradient directions (for qualityOf()).
std::vector<cv::Vec3f> chainLines(const SurfaceInput& in, const cv::Mat& edges, int hough,
                                  cv::Mat* angles = nullptr);
SurfaceInput surfaceInput(const cv::Mat& image, const ImageRoi& roi,
                          const segmentation::BoundaryOptions& boundary);

// The ROI's Canny edges at T_H (cv::Canny on the derivatives, L2 magnitude, then the mask).
cv::Mat surfaceEdges(const SurfaceInput& in, int canny_high);
// The same into *out, reusing its buffer (no page faults per T_H column).
void surfaceEdges(const SurfaceInput& in, int canny_high, cv::Mat* out);

struct SurfaceGrid {
  int th_min = 0, th_max = 255, th_step = 1;    // T_H
  int thg_min = 0, thg_max = 100, thg_step = 1;  // T_HG
  void check() const;  // throws rovis::Error(kBadArgument)
  int thCount() const { return (th_max - th_min) / th_step + 1; }
  int thgCount() const { return (thg_max - thg_min) / thg_step + 1; }
  int th(int i) const { return th_min + i * th_step; }
  int thg(int j) const { return thg_min + j * thg_step; }
};

struct QualitySurface {
  SurfaceGrid grid;
  cv::Mat y;      // CV_64F, rows = T_HG values, cols = T_H values
  cv::Mat lines;  // CV_32S, N at each grid point, saturated at N_max + 1
  double maximum(cv::Point* at_index = nullptr) const;  // the largest y and its (col, row)
};

QualitySurface naiveSurface(const SurfaceInput& in, const SurfaceGrid& grid,
                            const QualityOptions& options = {});
QualitySurface fastSurface(const SurfaceInput& in, const SurfaceGrid& grid,
                           const QualityOptions& options = {});

// One T_H column of the fast surface: y for every T_HG in [0, thg_max] from one edge map and its
// accumulator. Used by the surface and by the controller (which probes single points).
class ColumnEvaluator {
 public:
  ColumnEvaluator(const SurfaceInput& in, const QualityOptions& options);
  // y[t] for t = 0..thg_max, N in lines[t] (up to N_max + 1: where it is more, the walk stops
  // and lines[t] says N_max + 1).
  // removed_begin, removed_end (optional): `edges` are the last column's minus these pixels
  // (offsets y * cols + x); the explainer then updates only them.
  void column(const cv::Mat& edges, const segmentation::HoughAccumulator& acc, int thg_max,
              std::vector<double>* y, std::vector<int>* lines, const int* removed_begin = nullptr,
              const int* removed_end = nullptr);

 private:
  const SurfaceInput& in_;
  QualityOptions o_;
  std::optional<segmentation::LineExplainer> explainer_;  // buffers reused between columns
};

// CSV: "canny_high,hough_threshold,y,lines" one row per grid point.
void writeSurfaceCsv(const QualitySurface& s, const std::string& path);
// Heat map with axes, colour bar and an optional marked operating point and path (T_H, T_HG).
cv::Mat renderSurface(const QualitySurface& s, const std::vector<cv::Point>& path = {},
                      int scale = 3);

}  // namespace rovis::control
