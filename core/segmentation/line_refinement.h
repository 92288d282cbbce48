#pragma once
// Sub-pixel Hough lines. The accumulator is quantised (1 px in rho, 1 degree in theta: up to 2 px
// at the end of a 250 px border), which at a desk 1 m away is a centimetre in depth. Each line is
// re-fitted to its own edge pixels: those within the band of the line whose gradient is across
// it, each moved to the sub-pixel maximum of the gradient magnitude along the line's normal, and
// a Huber line fitted through them. Corners are then intersections of refined lines.
#include <optional>
#include <vector>

#include "segmentation/boundary_segmentation.h"

namespace rovis::segmentation {

struct LineRefineOptions {
  double band_px = 1.5;        // edge pixels this close to the Hough line belong to it
  double max_shift_px = 2.0;   // a fit further than this from the Hough line anywhere in the ROI
                               // is rejected and the Hough line kept
  int min_points = 12;
  void check() const;
};

// Refines `lines` (full-image coordinates) in place using s.edges, s.dx, s.dy (ROI-sized, ROI at
// s.roi.rect). Lines without enough support keep their Hough parameters.
void refineLines(const Segmentation& s, double alignment_tol_deg, const LineRefineOptions& o,
                 std::vector<Line>* lines);

// The line through one outline side's corners a and b (full-image pixels), fitted the same way
// to the edge pixels along that side only, without end_fraction of its length at either end
// (where the neighbouring sides' edges are): the side of a book rather than everything on its
// Hough line. nullopt when a and b coincide, fewer than o.min_points back it or the fit moves
// more than o.max_shift_px.
std::optional<Line> fitSide(const Segmentation& s, double alignment_tol_deg, const cv::Point2d& a,
                            const cv::Point2d& b, double end_fraction, const LineRefineOptions& o);

}  // namespace rovis::segmentation
