#pragma once
// Boundary feature extraction (paper Section III.B): Hough lines grouped into book candidates,
// a pair of parallel lines perpendicular to another pair of parallel lines; corners are the four
// intersections, first the top-left one, then clockwise.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/quad.h"
#include "features/line_support.h"
#include "segmentation/boundary_segmentation.h"

namespace rovis::features {

struct FeatureOptions {
  // Angles are measured on the desk plane when the ROI carries its homography (marker seen),
  // in the image otherwise.
  double parallel_tol_deg = 12.0;       // paper: |angle difference| < 12 deg (0.209 rad)
  double perpendicular_tol_deg = 12.0;  // paper: angle difference in [90 - 12, 90 + 12] deg
  // Without the homography (no marker, no desk measured in stereo: one photograph, an explicit
  // ROI) the angles are the image's, skewed by the perspective by up to 20 degrees for a desk
  // seen at 30-60 degrees from above. Simulated scenes 1-40 without the marker, 2D recognition
  // of the whole left image (books found of 112 / false): 12 / 12 degrees 24 / 46, 15 / 20 62 /
  // 66, 20 / 25 78 / 57, 25 / 30 78 / 59; the same with the head 10 and 20 degrees steeper:
  // 26 / 49 -> 35 / 55 of 57, 34 / 49 -> 78 / 61 of 112 (docs/paper-notes.md).
  double image_parallel_tol_deg = 20.0;
  double image_perpendicular_tol_deg = 25.0;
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
  // "Top + side face": a box whose top has no contrast against one side face (a dark spine
  // under a dark cover, pages under a light one) shows the top's other three sides and the
  // face's bottom edge on the desk, and its vertical edges cut the two corners at that bottom
  // edge, so only two corners are backed. Such an outline (no occluders) is kept when the two
  // unbacked corners are the ends of one side and that side and both lateral ones are backed
  // over side_face_min_support; it is marked (Candidate::side_face_side) and comes after every
  // other candidate. The stereo stage keeps it only where the box model lifts it to the top
  // (pipeline/side_faces.h, liftSideFaces); alone it is no book.
  bool side_face_outlines = true;
  double side_face_min_support = 0.8;
  int max_candidates = 20000;           // safety cap on the combinatorial expansion
  // Outlines of books partly hidden by objects in front (findCandidates with Occluders):
  // every side must still be seen over at least min_visible_side of its length, at least
  // min_hidden_perimeter of the outline and min_hidden_area of its area must lie under the
  // occluders (less hidden, a book keeps most of every side and the plain search has judged it
  // already), and at most max_hidden_area of its area may be covered.
  double min_visible_side = 0.05;
  double min_hidden_perimeter = 0.05;
  double min_hidden_area = 0.04;
  double max_hidden_area = 0.35;
  int hidden_side_run_px = 20;  // a lateral border stopping in the open, seen over this
  // The hidden side's seen stretch is examined from that corner over hidden_side_seen_px, or up
  // to the first hidden pixel, and must be at least hidden_side_min_seen_px long.
  int hidden_side_seen_px = 12;
  int hidden_side_min_seen_px = 4;
  double hidden_side_reach_px = 400;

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
  // With occluders: the fraction of the perimeter under them (its samples count neither as
  // backed nor as unbacked: side_support is over the seen part), and of the area under their
  // tops.
  double hidden_perimeter = 0;
  double hidden_area = 0;
  // >= 0: an outline with only the two corners of this side unbacked ("top + side face",
  // FeatureOptions::side_face_outlines); -1 for every other.
  int side_face_side = -1;

  double minSupport() const;
  double meanSupport() const;
  // Edge evidence of the outline as a whole: pixels of its sides on edges minus pixels off
  // edges. Larger outlines explain more of the image, gaps count against them.
  double evidence() const;
};

// The hidden side of a book that an occluder lies across: its Hough line is missing when only a
// short stretch of it is seen, by the corner where a lateral border of the book stops in the
// open. At every such end of a line's edge run (LineSupport::freeRunEnds), the line through it
// perpendicular to that border on the desk (in the image without the desk homography), moved
// along the border onto the edge pixels of the seen stretch, is a hidden side when they back
// 70 % of that stretch and it runs on into an occluder within hidden_side_reach_px. Lines of
// `existing` (within 2 degrees and 2 px at the end) are not repeated.
std::vector<segmentation::Line> hiddenSideLines(const segmentation::Segmentation& s,
                                                const LineSupport& support, const cv::Mat& labels,
                                                const std::vector<segmentation::Line>& existing,
                                                const FeatureOptions& options);

// Objects in front of the books, as seen in one view.
struct Occluders {
  cv::Mat labels;              // CV_8U of the ROI's size: bit j set where occluder j hides
  std::vector<Quad> outlines;  // occluder j's outline, full-image pixels (at most 8)
  // Occluder j is a part of an outline (hides nothing of it) when its outline lies inside that
  // one within partTolerance(j): part_tolerance_px[j], kPartTolerancePx where not given.
  std::vector<double> part_tolerance_px;
  static constexpr double kPartTolerancePx = 4.0;
  double partTolerance(size_t j) const {
    return j < part_tolerance_px.size() ? part_tolerance_px[j] : kPartTolerancePx;
  }
};

// Candidates strongest-evidence first (mean support, then area), "top + side face" outlines
// after all others. Duplicates are not removed here.
// With `occluders`: only outlines that run partly under one (their sides on the segmentation's
// lines and on hiddenSideLines; Candidate::lines then numbers the latter after s.lines), their
// support measured over what is seen (the paper counts books occluded by less than 30 %; an
// occluder's border crosses their sides, and the Hough line of a side stands on its seen
// stretches). A corner is backed over its seen samples, or hidden. An occluder whose outline
// lies inside the outline (within 4 px) hides nothing of it: it is a part of that cover, not in
// front of it. Throws rovis::Error(kBadArgument) for labels of another size or type, or more
// than 8 occluders.
// `plain`: the edge evidence along s.lines (LineSupport of s with the options' tolerances),
// when already built for this segmentation (the search under occluders runs on the segmentation
// already searched); built here when null. *support_out, when given, receives the one used
// (before any occluders are marked).
std::vector<Candidate> findCandidates(const segmentation::Segmentation& s,
                                      const FeatureOptions& options, bool* truncated = nullptr,
                                      const Occluders* occluders = nullptr,
                                      std::shared_ptr<const LineSupport> plain = nullptr,
                                      std::shared_ptr<const LineSupport>* support_out = nullptr);

}  // namespace rovis::features
