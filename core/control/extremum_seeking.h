#pragma once
// The closed loop of paper Section IV.B (Fig. 11): an extremum-seeking controller that changes
// the Canny threshold T_H and the Hough threshold T_HG to maximise the segmentation quality y
// (quality_measure.h) and stops where the gradient of y vanishes.
//
// The reference value of y is unknown (books of any size and colour), so the controller climbs.
// Its unit of work is one segmentation at a T_H (Canny, then the Hough votes): all T_HG are
// read from that accumulator, so the best T_HG for a T_H comes with it (a line search in T_HG
// for free), and extremum seeking runs over T_H on that profile: from a cold start a sampling of
// the T_H range, then a pattern search (step halved down to 1) that moves only on a strict
// improvement and stops when neither neighbour at unit step is better (the gradient vanishes).
// y is 0 wherever there are more than N_max lines (a plateau a local search cannot leave) and
// many threshold pairs give the same y (ridges, paper Fig. 10): on the zero plateau the step
// widens, on a ridge the first point reached is kept. From a warm start (the previous frame's
// thresholds, for live video) it starts there and samples the range only sparsely. The number
// of segmentations is bounded.
#include <map>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "control/quality_surface.h"
#include "segmentation/hough_accumulator.h"

namespace rovis::control {

// y at single threshold points, for one image. A T_H column (all T_HG at once) is computed on
// first use and kept; the Hough votes are updated from the previous column's edges.
class QualityProbe {
 public:
  QualityProbe(SurfaceInput input, const QualityOptions& options = {});
  QualityProbe(const QualityProbe&) = delete;  // the evaluator refers to the input
  QualityProbe& operator=(const QualityProbe&) = delete;
  double y(int canny_high, int hough);  // counts one evaluation
  int lines(int canny_high, int hough);  // N there (part of the same measurement)
  int evaluations() const { return evaluations_; }
  int nMax() const { return n_max_; }
  const SurfaceInput& input() const { return in_; }
  int columns() const { return static_cast<int>(columns_.size()); }

 private:
  SurfaceInput in_;
  ColumnEvaluator eval_;
  segmentation::HoughAccumulator acc_;
  cv::Mat last_edges_;
  struct Column {
    std::vector<double> y;
    std::vector<int> lines;
  };
  const Column& column(int canny_high);
  std::map<int, Column> columns_;
  int evaluations_ = 0;
  int n_max_ = 100;
};

struct ControllerOptions {
  // T_H range searched. At low T_H the edge map is mostly sensor noise and wood grain, and y
  // still rises there, so the search starts above them (floor_gradient_factor).
  int th_min = 10, th_max = 255;
  // The searched T_H range starts at this times the median gradient magnitude of the ROI (at
  // least th_min): what the wood grain and the sensor noise give, which scale with the light.
  // 0 = start at th_min. 3 was chosen on sweeps with seeds 7 and 11 (docs/paper-notes.md).
  double floor_gradient_factor = 3.0;
  int thg_min = 0, thg_max = 100;  // T_HG range searched
  // The profile of y over T_H (best T_HG at each) has narrow spikes where N just reaches N_max,
  // so it is sampled densely and the local search runs from several of the best samples.
  // Chosen by simulating the search on the exact profiles of seeds 301-350 and checked on seeds
  // 401-450 (docs/paper-notes.md, "Closed loop").
  int coarse_th_step = 4;          // cold start: T_H sampled at this step first
  int warm_sweep_step = 8;         // warm start: ... and at this one, besides the start
  int refine_starts = 4;           // the pattern search runs from this many best samples
  int refine_radius = 3;           // ... after every T_H within this of each start is evaluated
  // Live video: the previous frame's y (negative = unknown). When y at the warm start is still
  // at least warm_keep_fraction of it, the light and the scene have not changed much and the
  // sparse sampling is skipped (only the local search runs).
  double warm_reference_y = -1;
  double warm_keep_fraction = 0.8;
  int initial_step = 4;            // then a pattern search in T_H, step halved down to 1
  int max_evaluations = 100;       // segmentations (T_H columns) per frame
  void check() const;              // throws rovis::Error(kBadArgument)
};

struct ControllerResult {
  int canny_high = 0, hough = 0;
  int th_floor = 0;               // where the T_H search started (ControllerOptions)
  double y = 0;
  int evaluations = 0;
  bool converged = false;         // stopped because no unit step improves y
  // (T_H, T_HG) from the start (warm start or best sample) to the end: the winning local
  // search's start, then its accepted moves.
  std::vector<cv::Point> path;
};

ControllerResult seekThresholds(QualityProbe& probe, const std::optional<cv::Point>& warm_start,
                                const ControllerOptions& options = {});

// The T_H floor of the search for this input (floor_gradient_factor times the median gradient
// magnitude, within [th_min, th_max]).
int gradientFloor(const SurfaceInput& in, const ControllerOptions& options);

}  // namespace rovis::control

namespace rovis::control {

// The closed loop on one image: the ROI's derivatives as the chain computes them (boundary
// options: blur, low ratio), then seekThresholds(). The chain then runs with the result's
// thresholds.
ControllerResult tuneThresholds(const cv::Mat& image, const ImageRoi& roi,
                                const segmentation::BoundaryOptions& boundary,
                                const std::optional<cv::Point>& warm_start,
                                const QualityOptions& quality = {},
                                const ControllerOptions& controller = {});

}  // namespace rovis::control
