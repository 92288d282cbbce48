#pragma once
// The boundary segmentation quality y of paper Eq. 10 (Section IV.A), the controlled variable
// of the closed loop:
//
//   y = exp(-N / N_max) * sum_{n in candidates} N_f(n) / A_ROI   if N <= N_max,   0 otherwise,
//
// N the number of Hough lines, the candidates all line quadruples that form a book outline
// (two lines parallel within 12 degrees, perpendicular within 90 +- 12 degrees to two others,
// all four corners inside the ROI), N_f(n) the edge pixels covered by candidate n's four sides.
// The printed equation has exp(+N / N_max), which grows with N, while the text says "y decays to
// zero when the number of Hough lines increases"; this follows the text (docs/paper-notes.md).
//
// The lines are cv::HoughLines output on the ROI's Canny edges, with their votes, in ROI
// coordinates. Everything is integer arithmetic up to the final scaling, so the value does not
// depend on the order of the lines: the fast surface (quality_surface.h) reproduces it exactly.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace rovis::control {

struct QualityOptions {
  int n_max = 100;                     // N_max: more Hough lines than this give y = 0
  double parallel_tol_deg = 12.0;      // paper Section III.B
  double perpendicular_tol_deg = 12.0;
  double min_side_px = 20.0;           // a candidate's sides are at least this long
  // With gradient directions given, an edge pixel is covered by a side only if its gradient
  // lies across it within this angle (texture crossing a side is not the side's boundary).
  double alignment_tol_deg = 22.5;
  void check() const;                  // throws rovis::Error(kBadArgument)
};

struct Quality {
  double y = 0;
  int lines = 0;              // N
  int64_t candidates = 0;     // N_#
  int64_t covered = 0;        // sum of N_f over the candidates, pixels
};

// y for one edge map (CV_8U, ROI-sized, non-zero = edge) and its Hough lines (rho, theta, votes)
// in ROI coordinates; roi_area is A_ROI in pixels (> 0).
// angles: optional CV_32F map of the edge pixels' gradient directions in [0, pi) (NaN elsewhere,
// segmentation::LineExplainer::gradientAngles()); without it every edge pixel counts.
Quality qualityOf(const cv::Mat& edges, const std::vector<cv::Vec3f>& lines, double roi_area,
                  const QualityOptions& options = {}, const cv::Mat& angles = cv::Mat());

// y from its parts (shared by every way of computing it).
double qualityValue(int lines, int64_t covered, double roi_area, int n_max);

namespace detail {

// One Hough line prepared for candidate tests: direction, and the edge pixels it covers as a
// prefix count over 1 px steps along it inside the ROI rectangle.
struct PreparedLine {
  double rho = 0, theta = 0, c = 1, s = 0;
  double t0 = 0;                 // parameter of the first step (integer)
  std::vector<int32_t> prefix;   // prefix[i] = covered steps among the first i
  int covered(double ta, double tb) const;  // covered steps with parameter in [ta - 0.5, tb + 0.5]
};
PreparedLine prepareLine(const cv::Vec3f& line, const cv::Mat& edges, const cv::Mat& angles,
                         double alignment_tol_deg);

bool meet(const PreparedLine& a, const PreparedLine& b, double* x, double* y);
double along(const PreparedLine& l, double x, double y);  // parameter of point (x, y) on l

// Angle relation of two lines: 1 parallel, 2 perpendicular, 0 neither.
int relation(const PreparedLine& a, const PreparedLine& b, const QualityOptions& o);

// The candidate with parallel pair (a, b) and parallel pair (c, d); false when a corner is
// outside the ROI or a side too short, else *covered = N_f.
bool candidate(const PreparedLine& a, const PreparedLine& b, const PreparedLine& c,
               const PreparedLine& d, const cv::Size& roi, const QualityOptions& o,
               int64_t* covered);

}  // namespace detail
}  // namespace rovis::control
