#pragma once
// Books partly hidden by other books lying on them (the paper counts books occluded by less than
// 30 %). The plain candidate search needs every side of an outline backed by edges over half its
// length; a book lying across another hides a stretch of the lower one's sides, often most of
// one side. Once the books in front are known, their boxes (top and side faces, both views) mark
// what is hidden, and the search runs again with the hidden stretches excused
// (features::findCandidates with a mask). A new outline becomes a book when its stereo match
// passes the same checks as any other (where the best-correlating right partner cannot lie on
// the desk even repaired, the others are repaired too: matchOutlines' repair_others), its top
// levelled where the one-side repair lays it flat (levelFlatCover), a chosen book higher above
// the desk overlaps it (the occluder that hid it), and every other chosen book it overlaps lies
// in its plane, inside it: a visible part of this very cover, which it replaces. A chosen book
// that a higher one lies against, with no lower one, may be such a seen part whose right
// outline is a side face off: it counts as inside within ChainOptions::seen_part_tolerance_px
// instead of 4 px, and may lie lower than the cover.
#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/book_selection.h"
#include "stereo/height_map.h"

namespace rovis::pipeline {

// What chosen book `m` covers in one view (`left` selects the camera), as the delivered pixels
// whose convex hull it is: its top's corners, the top dropped towards `desk` by at most
// max_drop_m (its side faces), and its reported outline.
std::vector<cv::Point2d> boxPoints(const StereoMatch& m, const ViewResult& view_left,
                                   const camera::StereoCalibration& calib, const stereo::Plane& desk,
                                   bool left, double max_drop_m);

// The pixels of `roi` covered by the boxes of the first 8 `books` (top face and its drop towards
// `desk`, by at most max_drop_m), grown by grow_px, book j as bit j; their outlines in that view.
// `left` selects the camera.
features::Occluders occluders(const std::vector<StereoMatch>& books, const ViewResult& view_left,
                              const camera::StereoCalibration& calib, const stereo::Plane& desk,
                              const ImageRoi& roi, bool left, int grow_px, double max_drop_m);

// Adds the books that `kept` hides to `kept` (and their outlines to the views' candidates and
// positives), removing the kept parts they replace. Needs the desk plane; does nothing without.
void addOccludedBooks(StereoResult* res, std::vector<StereoMatch>* kept, const cv::Mat& grey_L,
                      const cv::Mat& grey_R, const camera::StereoCalibration& calib,
                      const ChainOptions& o);

// Books that cannot both lie where they were found: a chosen book whose top, dropped onto the
// desk plane, lies under the tops of books higher above the desk (more than same_plane_m) over
// more than max_covered of its area. Either the higher outline is no book lying on it (an
// outline joining the borders of two books), or the lower one is none (a part of the higher
// book, or of the desk beside it, taken for a book below). The dense heights at the covered
// part of the lower top, as the left view sees it, tell: mostly nearer the lower top's height,
// the higher book that covers most of it goes, else the lower one. Without heights the lower
// one goes. Repeated until no such pair is left. Needs the final heights (StereoMatch::height).
void dropImpossibleStacks(std::vector<StereoMatch>* kept, const stereo::Plane& desk,
                          const stereo::HeightMap* heights, const camera::StereoCalibration& calib,
                          double same_plane_m, double max_covered);

// Sets Book3D::under_another: book b lies under book a when a is more than same_plane_m higher
// above `desk` and their tops, dropped onto the desk plane, overlap by more than min_overlap of
// the smaller one.
void markBooksUnderOthers(std::vector<Book3D>* books, const stereo::Plane& desk, double same_plane_m,
                          double min_overlap = 0.02);

}  // namespace rovis::pipeline
