#pragma once
// From classified outlines in both views to the books: stereo correspondence, physical checks
// against the desk plane (book_matching.cpp), and suppression of outlines that describe the same
// book (book_selection.cpp).
#include <array>
#include <optional>
#include <utility>
#include <functional>
#include <vector>

#include "pipeline/recognition_chain.h"

namespace rovis::pipeline {

struct StereoMatch {
  // Indices into the views' positives; right = -1 for a top lifted from the left view alone
  // (side_faces.h, liftLeftOutline).
  int left = -1, right = -1;
  stereo::StereoBook book;
  Quad image_right;           // delivered right pixels, corresponding to the left corners
  double score = 0;
  std::optional<double> height;  // mean corner height above the desk
  // Set when the reported corners differ from the left outline's: liftSideFaces() moved it from
  // "top + side face" to the top face, or mergeCoverParts() (cover_parts.h) joined it with its
  // neighbour.
  std::optional<Quad> outline_left;
  const Quad& leftCorners(const ViewResult& left) const {
    return outline_left ? *outline_left : left.positives[this->left].corners;
  }
  // Edge evidence of the outline in both views (Candidate::evidence of the matched outlines).
  // Without a right outline the left one's counts twice: its right counterpart cannot exist as
  // an outline (liftLeftOutline), and counted once the top lost to its own printed frames,
  // which both views outline (the VTK renders, scenes 1-100: 261 / 16 found / false against
  // 259 / 17 without the lift either way; scenes 1-100 277 / 10 against 276 / 10).
  double evidence(const ViewResult& left, const ViewResult& right) const {
    const double l = left.positives[this->left].candidate.evidence();
    return this->right >= 0 ? l + right.positives[this->right].candidate.evidence() : 2 * l;
  }
};

// The lowest and the highest of the corners' heights above `desk`.
std::pair<double, double> heightRange(const Corners3& X, const stereo::Plane& desk);

// The sides of a match's outline that lie on the desk in 3D rather than at its top's height:
// lower than (1 - side_line_drop) times the height of its corners (sideLineHeight, measured
// where a side crosses the epipolar lines by asin(side_line_min_sin) at least). F is the pair's
// fundamental matrix.
std::array<bool, 4> sidesOnDesk(const stereo::StereoBook& book, const camera::StereoCalibration& calib,
                                const cv::Matx33d& F, const stereo::Plane& desk, const ChainOptions& o);

// The match's left corners at the height of the level plane (parallel to `desk`) that carries
// its cover best onto the right view (stereo::levelCoverHeight over grid x grid samples, between
// its lowest and its highest corner 1 cm either way, no lower than the desk); nullopt where that
// correlation finds none (a flat or dark cover). grey_L, grey_R: the pair, 8-bit grey.
std::optional<Corners3> levelTop(const StereoMatch& m, const camera::StereoCalibration& calib,
                                 const cv::Mat& grey_L, const cv::Mat& grey_R,
                                 const stereo::Plane& desk, int grid);

// Angle between a book's top (its frame's z axis) and the desk plane, degrees.
double tiltDeg(const stereo::StereoBook& book, const stereo::Plane& desk);

// Whether a book's top can lie as triangulated: every corner between min_height_above_desk_m
// and max_height_above_desk_m above the desk, the top within max_tilt_deg of it.
bool liesOnDesk(const stereo::StereoBook& book, const stereo::Plane& desk, const ChainOptions& o);

// For every left outline the best right outline (appearance, epipolar distance, 3D shape); the
// chosen match must then be physically plausible on the desk, or the outline is dropped (a
// worse match is not tried instead: that is how a sheet of paper gets lifted into the air)
// unless the one-side repair (repairOneSide, by at most repair_implausible_max_shift_px) makes
// it a level top. With `repair_others` (the search for books under books, whose outlines
// already run under a chosen book), where the best partner's repair cannot lie on the desk, the
// other partners that fit the outline are repaired as well: a right outline with one side on a
// side face's bottom correlates better than the book's own there (docs/paper-notes.md,
// twenty-first session).
// `desk_source`: where `desk` comes from (a plane measured in stereo is trusted less locally:
// side_faces.h, liftLeftOutline).
std::vector<StereoMatch> matchOutlines(const ViewResult& left, const ViewResult& right,
                                       const cv::Mat& grey_L, const cv::Mat& grey_R,
                                       const camera::StereoCalibration& calib,
                                       const std::optional<stereo::Plane>& desk,
                                       const ChainOptions& o, DeskSource desk_source,
                                       bool repair_others = false);

// A left and a right outline that agree on the epipolar lines but not on a rectangle in 3D:
// one side may lie on the wrong line in one view (a side face's edge next to a border that has
// no Hough line of its own). The top is parallel to the desk through the opposite side's
// corners; the side is taken from the other view through that plane and accepted when it moves
// by 1 px to max_shift_px (repair_max_shift_px, or repair_implausible_max_shift_px for a pair
// that fits the shape but not the desk), the view's edges back it over min_mean_support of its
// length (they are there, the Hough line is not) or the replaced side lies where the bottom edge of the
// side face below it would be (within the SideFaceOptions search: the top's border has no
// contrast against a side face of its colour, lit as brightly, in that view), and the 3D quad
// then passes the shape checks. The best-shaped of the eight hypotheses (view, side), in ideal
// pixels.
struct RepairedPair {
  Quad ideal_left, ideal_right;
  int view = 0;  // 0: a left side was replaced, 1: a right one
};
std::optional<RepairedPair> repairOneSide(const Quad& ideal_left, const Quad& ideal_right,
                                          const ViewResult& left, const ViewResult& right,
                                          const camera::StereoCalibration& calib,
                                          const cv::Matx33d& F, const stereo::Plane& desk,
                                          const ChainOptions& o, double max_shift_px);

// Indices of the matches that are books: outlines that run down a book's visible side face to
// the desk are replaced by the top face they contain; then largest first, an outline is dropped
// when it mostly overlaps a kept one in the same plane (inner cover frames) or reuses its right
// outline. grey_L, grey_R: the pair (delivered pixels, 8-bit grey), for the level tops the side
// faces are predicted from (ChainOptions::selection_level_grid).
std::vector<int> selectBooks(const std::vector<StereoMatch>& matches, const ViewResult& left,
                             const ViewResult& right, const camera::StereoCalibration& calib,
                             const std::optional<stereo::Plane>& desk, const ChainOptions& o,
                             const cv::Mat& grey_L, const cv::Mat& grey_R);

// Nested near-ties: in `order` (a permutation of 0 .. n - 1, most edge evidence first by
// `rank`), an outline b that
// nests(a, b) (a with a side moved outwards, by the caller's rule) and lies within `fraction` of
// a's rank (> 0), below a, is moved up to just before a; every b within that window is tried, and each
// moves at most once. Used by selectBooks and by the 2D result (view_books.h).
void promoteNestedTies(std::vector<int>* order, const std::function<double(int)>& rank,
                       double fraction, const std::function<bool(int, int)>& nests);

// `outer` is `inner` with one side moved outwards: two corners within 2 px of inner's, the other
// two on a side parallel (within 3 degrees) to inner's, and inner inside outer. Returns that
// side of inner (from corner i to i + 1), or -1; `outer_side`, when given, gets the index of
// that side in outer's own corner order.
int oneSideMovedOut(const Quad& inner, const Quad& outer, int* outer_side = nullptr);

// Whether the camera at C sees the face below side k of the top `top` (world): C lies outside
// the vertical plane through that side, i.e. beyond it as seen from the top's centre.
bool sideFaceFacesCamera(const Corners3& top, int k, const cv::Vec3d& C);

// `outer` is `inner` with two adjacent sides k and k + 1 moved outwards: the corner between
// the other two within 2 px of inner's, the two corners beside it on inner's lines through that
// corner (within 1.5 px), the moved sides parallel (within 3 degrees) to inner's, and inner
// inside outer. Returns k (the first of the two sides, from corner k), or -1.
int twoSidesMovedOut(const Quad& inner, const Quad& outer);

}  // namespace rovis::pipeline
