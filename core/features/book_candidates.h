#pragma once
// Boundary feature extraction (paper Section III.B): Hough lines grouped into book candidates,
// a pair of parallel lines perpendicular to another pair of parallel lines; corners are the four
// intersections, first the top-left one, then clockwise.
#include <array>
#include <vector>

#include "common/quad.h"
#include "segmentation/boundary_segmentation.h"

namespace rovis::features {

struct FeatureOptions {
  // Angles are measured on the desk plane when the ROI carries its homography (marker seen),
  // in the image otherwise.
  double parallel_tol_deg = 12.0;       // paper: |angle difference| < 12 deg (0.209 rad)
  double perpendicular_tol_deg = 12.0;  // paper: angle difference in [90 - 12, 90 + 12] deg
  double min_side_px = 25.0;            // shorter sides cannot be measured reliably
  // A side is backed by edges where an edge pixel lies within support_tolerance_px of it. The
  // weakest side must be backed over min_side_support of its length (a book hidden by < 30 %
  // keeps most of each border), the four sides together over min_mean_support.
  double support_tolerance_px = 1.5;
  double alignment_tol_deg = 22.5;      // the edge's gradient must be across the side
  double min_side_support = 0.5;
  double min_mean_support = 0.7;
  // A corner is backed when both of its sides carry edges right up to it (over corner_reach_px
  // or a fifth of the side, whichever is shorter). Lines extended past their edges meet in empty
  // space; a book hidden by less than 30 % keeps at least three corners.
  double corner_reach_px = 20.0;
  int min_backed_corners = 3;
  int max_candidates = 20000;           // safety cap on the combinatorial expansion

  void check() const;  // throws rovis::Error(kBadArgument)
};

struct Candidate {
  Quad corners;                 // top-left first, clockwise on screen, full-image pixels
  std::array<int, 4> lines{};   // line index of side i (from corner i to corner i + 1)
  std::array<double, 4> side_support{};  // fraction of each side backed by edge pixels
  // The paper's N_f and N_b: edge and non-edge pixels covered by the candidate's Hough lines
  // between its corners, a line covering the pixels within 1 px of it (2 px wide). A clean,
  // straight border gives N_f / N_b near 1, a line through texture more. Counts are normalised
  // for the side's angle (see findCandidates), as the paper's books were axis-aligned.
  int foreground_px = 0;
  int background_px = 0;
  double area_px = 0;

  double minSupport() const;
  double meanSupport() const;
  // Edge evidence of the outline as a whole: pixels of its sides on edges minus pixels off
  // edges. Larger outlines explain more of the image, gaps count against them.
  double evidence() const;
};

struct SideCount {
  int samples = 0;     // one per row (steep lines) or column of the side
  int backed = 0;      // samples with an edge pixel within the support tolerance
  int foreground = 0;  // N_f of this side
  int background = 0;  // N_b of this side
};

// Edge evidence along every line, precomputed once per segmentation (prefix sums over the
// line's rows or columns) so that any side's counts are an O(1) look-up.
class LineSupport {
 public:
  LineSupport(const segmentation::Segmentation& s, double tolerance_px, double alignment_tol_deg);
  SideCount count(int line, const cv::Point2d& from, const cv::Point2d& to) const;

 private:
  struct Profile {
    bool steep = false;   // walks rows (else columns)
    int first = 0;        // first row or column
    std::vector<int> backed, fg, bg;  // prefix sums
  };
  std::vector<Profile> profiles_;
  std::vector<segmentation::Line> lines_;
};

// Candidates strongest-evidence first (mean support, then area). Duplicates are not removed here.
std::vector<Candidate> findCandidates(const segmentation::Segmentation& s,
                                      const FeatureOptions& options, bool* truncated = nullptr);

}  // namespace rovis::features
