#pragma once
// The paper's Section V on the simulator: a sweep of stereo pairs over illumination, every
// thresholding method run on every pair, scored against the ground truth, and the statistics of
// Table II (max, mean and standard deviation of |X_e|, |Y_e|, |Z_e| and |Psi_e|) together with
// detection and false-detection rates per illumination band.
//
// Qt-free and deterministic for a sweep seed (the timings aside). The report files are written by
// eval/evaluation_report.h.
#include <array>
#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "camera/stereo_calibration.h"
#include "eval/scene_evaluation.h"
#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"

namespace rovis::eval {

// ---- The sweep ---------------------------------------------------------------------------------

// The illumination is stratified log-uniform: [min_lux, max_lux] is cut into `pairs` intervals of
// equal width in log(lux) and pair i gets a uniformly drawn value in interval i. Every band then
// holds a share of the pairs proportional to its log width (for the default 200 pairs over
// [15, 1200] lx: 63 dark, 55 dim, 57 normal, 25 bright), which a plain random draw would only give
// on average. Pairs come in increasing illumination; their scenes are independent of it.
struct SweepOptions {
  int pairs = 200;        // stereo pairs, [1, 100000]
  uint64_t seed = 1;      // scenes, illumination jitter, daylight share and sensor noise
  double min_lux = 15.0;  // illumination interval of the paper, lux
  double max_lux = 1200.0;
  double min_daylight = 0.0;  // share of window daylight, uniform per pair in this interval
  double max_daylight = 1.0;
  double window_gradient = 0.6;  // daylight change across the desk (sim::Illumination)
  int catalog_size = 30;         // the paper's 30 book objects (sim::libraryCatalog)
  uint64_t catalog_seed = 2010;
  int min_books = 1, max_books = 5;  // per scene; stacking and clutter as the generator makes them
  void check() const;                // throws rovis::Error(kBadArgument)
};

struct PairSpec {
  int index = 0;
  uint64_t scene_seed = 0, noise_seed = 0;
  sim::Illumination light;
};

std::vector<PairSpec> makeSweep(const SweepOptions& sweep);
sim::SceneOptions sweepSceneOptions(const SweepOptions& sweep);  // with the catalog

// ---- Illumination bands ------------------------------------------------------------------------

struct Band {
  const char* name;
  double lo_lux, hi_lux;  // [lo, hi); the last band includes its upper edge
};
constexpr int kBandCount = 4;
// dark [15, 60), dim [60, 200), normal [200, 700), bright [700, 1200].
const std::array<Band, kBandCount>& illuminationBands();
// Band index of an illumination. Values below 15 lx count as dark and above 1200 lx as bright
// (sweeps with --min-lux / --max-lux outside the paper's interval).
int bandOf(double lux);

// ---- Methods -----------------------------------------------------------------------------------

// What a method did on one stereo pair (the left image's thresholds).
struct MethodInfo {
  double canny_high = 0;  // T_H
  double low_ratio = 0;   // T_L / T_H
  int hough = 0;          // T_HG
  int evaluations = 0;    // quality measure evaluations (closed loop); 0 for the others
};

// One way of choosing the segmentation thresholds, run as the whole chain on a stereo pair. May
// throw rovis::Error (e.g. marker not in view); the runner records that and carries on.
struct Method {
  std::string name;
  std::function<pipeline::StereoResult(const cv::Mat& left, const cv::Mat& right,
                                       const camera::StereoCalibration& calib, MethodInfo* info)>
      run;
};

// The paper's open loop: the thresholds of `base` (T_H = 70, T_L = 0.4 T_H, T_HG = 40 by default,
// chosen at 500 lx artificial light), whatever the image.
Method openLoopMethod(const pipeline::ChainOptions& base = {});
// Canny thresholds from the median m of the grey ROI pixels: T_L = 0.67 m, T_H = 1.33 m; the Hough
// threshold of `base`.
Method medianMethod(const pipeline::ChainOptions& base = {});
// Canny thresholds from Otsu's threshold t of the grey ROI pixels: T_H = t, T_L = t / 2; the
// Hough threshold of `base`.
Method otsuMethod(const pipeline::ChainOptions& base = {});

// The grey-level statistics those two use, over the ROI (its mask when it has one). The ROI is the
// one the chain finds (pipeline::findRoi on segmentation::toGrey of the image).
double roiMedian(const cv::Mat& grey, const ImageRoi& roi);
double roiOtsu(const cv::Mat& grey, const ImageRoi& roi);

// ---- Results -----------------------------------------------------------------------------------

// One book on the desk of one pair, for one method.
struct BookRow {
  int pair = 0;
  double lux = 0, daylight = 0;
  std::string method;
  int truth_id = 0;        // index in the scene (sim::BookTruth::id)
  int catalog_index = -1;  // which of the catalog's books
  std::string title;
  double occluded = 0;  // max over the two views
  bool stacked = false;
  bool required = false;  // must be found (MatchOptions: < 30 % hidden, inside both images)
  bool matched = false;   // a reported book lies within 8 px of it (required or not)
  cv::Vec3d position_error{0, 0, 0};  // detection - truth, metres (X_e, Y_e, Z_e); 0 unmatched
  double position_error_m = 0, psi_error_deg = 0, corner_px = 0;
  // Where a book that had to be found was lost (lossName(), diagnoseScene); "method failed"
  // when the method threw; empty for books that need not be found.
  std::string loss;
  MethodInfo info;
};

// One pair, for one method.
struct PairRow {
  int pair = 0;
  uint64_t scene_seed = 0;
  double lux = 0, daylight = 0;
  std::string method;
  int books_on_desk = 0, clutter = 0;
  int required = 0, found = 0, detections = 0, false_detections = 0;
  double time_ms = 0;  // the method's run (thresholds and chain)
  std::vector<FalseKind> false_kinds;  // what each false detection is (diagnoseFalseDetections)
  std::string error;   // non-empty when the method threw; then nothing was detected
  MethodInfo info;
};

struct EvaluationRun {
  SweepOptions sweep;
  std::vector<std::string> methods;  // in the order given
  std::vector<BookRow> books;
  std::vector<PairRow> pairs;
  double seconds = 0;  // wall time of the whole run, rendering included
};

// Called after each pair with that pair's rows (one per method), e.g. for a progress line.
using EvaluationProgress = std::function<void(const PairSpec&, const std::vector<PairRow>&)>;

// Renders every pair once and runs every method on it. Throws rovis::Error(kBadArgument) for a bad
// sweep, no methods or two methods of one name.
EvaluationRun runEvaluation(const SweepOptions& sweep, const std::vector<Method>& methods,
                            const EvaluationProgress& progress = {},
                            const MatchOptions& match = {});

// ---- Statistics --------------------------------------------------------------------------------

// Of the absolute values; std is the sample standard deviation (n - 1), 0 for n < 2.
struct ErrorStats {
  int n = 0;
  double max = 0, mean = 0, std = 0;
};
ErrorStats absStats(const std::vector<double>& values);

struct Counts {
  int pairs = 0, failed_pairs = 0;
  int required = 0, found = 0, detections = 0, false_detections = 0;
  double detectionRate() const;  // found / required (1 when nothing was required)
  double falseRate() const;      // false / reported (0 when nothing was reported)
};

struct ErrorSet {  // over the matched books: metres, and degrees for psi
  ErrorStats x, y, z, position, psi;
};

struct MethodSummary {
  std::string method;
  Counts overall;
  std::array<Counts, kBandCount> bands;
  ErrorSet errors;
  std::array<ErrorSet, kBandCount> band_errors;
  double mean_ms = 0;
  double mean_evaluations = 0;
};

// One summary per method of the run, in its order.
std::vector<MethodSummary> summarize(const EvaluationRun& run);

}  // namespace rovis::eval
