#pragma once
// The chosen books made more exact after the selection: their sides fitted to their own edges,
// their depth from their covers (recognition_chain.cpp calls these on the kept matches).
#include <vector>

#include "pipeline/book_selection.h"
#include "pipeline/recognition_chain.h"

namespace rovis::pipeline {

// Each chosen book's outlines in both views with their sides fitted to their own edges: the
// Hough line of a side is fitted to everything on it across the ROI (another book's border in
// line with it, a side face's edge next to it), the side is the border between its corners.
// Corners move by at most 2 px; the book is triangulated again and kept as it was where the new
// corners fail the shape checks.
void fitBookSides(std::vector<StereoMatch>* matches, const StereoResult& res,
                  const camera::StereoCalibration& calib, const ChainOptions& o);

// One side on the wrong line in one view (3 px on a side face's or a shadow's edge) tilts a
// top by several degrees and puts it 1-2 cm off. Books lie flat: where m's top tilts more than
// flat_cover_max_tilt_deg, the one-side repair (repairOneSide: a side taken from the other view
// through the level plane of the opposite side's corners, backed by the view's edges) replaces
// it when the repaired top lies within flat_cover_max_tilt_deg of the desk and that halves the
// tilt. Used for a cover the correlation cannot place (refineDepths), and for a book found under
// another before its height is compared with theirs (occluded_books.h). m's outlines belong to
// the views lv and rv; F is the pair's fundamental matrix.
void levelFlatCover(StereoMatch* m, const ViewResult& lv, const ViewResult& rv,
                    const stereo::Plane& desk, const cv::Mat& grey_L, const cv::Mat& grey_R,
                    const camera::StereoCalibration& calib, const cv::Matx33d& F,
                    const ChainOptions& o);

// Each chosen book's depth from its cover's plane (stereo/cover_plane.h). A chosen book lying
// higher on this one hides part of its cover, with its side faces down to this one's top
// (boxPoints): those samples are left out. The corners move only along their epipolar lines, so
// the book stays where it was in the left view. What hides what is taken from the matches as
// selected, before any of them is refined. A book whose refined top does not lie on the desk as a
// book does (liesOnDesk) is dropped.
// A top whose cover is too flat for that and that tilts more than
// ChainOptions::flat_cover_max_tilt_deg against the desk is repaired to lie level where the
// one-side repair (book_selection.h, repairOneSide) lays it within that of the desk.
void refineDepths(std::vector<StereoMatch>* matches, const StereoResult& res,
                  const cv::Mat& grey_L, const cv::Mat& grey_R,
                  const camera::StereoCalibration& calib, const ChainOptions& o);

}  // namespace rovis::pipeline
