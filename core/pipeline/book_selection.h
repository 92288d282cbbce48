#pragma once
// From classified outlines in both views to the books: stereo correspondence, physical checks
// against the desk plane, and suppression of outlines that describe the same book.
#include <optional>
#include <vector>

#include "pipeline/recognition_chain.h"
#include "stereo/height_map.h"

namespace rovis::pipeline {

struct StereoMatch {
  int left = -1, right = -1;  // indices into the views' positives
  stereo::StereoBook book;
  Quad image_right;           // delivered right pixels, corresponding to the left corners
  double score = 0;
  std::optional<double> height;  // mean corner height above the desk
  // Set when the reported corners differ from the left outline's: liftSideFaces() moved it from
  // "top + side face" to the top face, or mergeCoverParts() joined it with its neighbour.
  std::optional<Quad> outline_left;
  const Quad& leftCorners(const ViewResult& left) const {
    return outline_left ? *outline_left : left.positives[this->left].corners;
  }
  // Edge evidence of the outline in both views (Candidate::evidence of the matched outlines).
  double evidence(const ViewResult& left, const ViewResult& right) const {
    return left.positives[this->left].candidate.evidence() +
           right.positives[this->right].candidate.evidence();
  }
};

// For every left outline the best right outline (appearance, epipolar distance, 3D shape); the
// chosen match must then be physically plausible on the desk, or the outline is dropped (a
// worse match is not tried instead: that is how a sheet of paper gets lifted into the air).
std::vector<StereoMatch> matchOutlines(const ViewResult& left, const ViewResult& right,
                                       const cv::Mat& grey_L, const cv::Mat& grey_R,
                                       const camera::StereoCalibration& calib,
                                       const std::optional<stereo::Plane>& desk,
                                       const ChainOptions& o);

// A left and a right outline that agree on the epipolar lines but not on a rectangle in 3D:
// one side may lie on the wrong line in one view (a side face's edge next to a border that has
// no Hough line of its own). The top is parallel to the desk through the opposite side's
// corners; the side is taken from the other view through that plane and accepted when it moves
// by 1 px to repair_max_shift_px, the view's edges back it over min_mean_support of its length
// (they are there, the Hough line is not) and the 3D quad then passes the shape checks. The
// best-shaped of the eight hypotheses (view, side), in ideal pixels.
struct RepairedPair {
  Quad ideal_left, ideal_right;
  int view = 0;  // 0: a left side was replaced, 1: a right one
};
std::optional<RepairedPair> repairOneSide(const Quad& ideal_left, const Quad& ideal_right,
                                          const ViewResult& left, const ViewResult& right,
                                          const camera::StereoCalibration& calib,
                                          const cv::Matx33d& F, const stereo::Plane& desk,
                                          const ChainOptions& o);

// Indices of the matches that are books: outlines that run down a book's visible side face to
// the desk are replaced by the top face they contain; then largest first, an outline is dropped
// when it mostly overlaps a kept one in the same plane (inner cover frames) or reuses its right
// outline.
std::vector<int> selectBooks(const std::vector<StereoMatch>& matches, const ViewResult& left,
                             const ViewResult& right, const camera::StereoCalibration& calib,
                             const std::optional<stereo::Plane>& desk, const ChainOptions& o);



// Whether the surface of a top outline (left pixels as delivered) runs on beyond its sides: of
// its four sides the largest fraction of the surface beyond it (from 4 px out to a quarter of
// the outline's extent across that side, over the side's middle 70 %) that lies within tol_m of
// the outline's own surface (the median height of its interior, inset by 15 %). A book's top
// ends at its borders (the desk, a side face or a lower book lies beyond them); a cover part,
// a printed frame or a title block is surrounded by more of the same cover. 0 when the map has
// too few heights inside the outline or beyond every side to tell.
double surfaceBeyond(const stereo::HeightMap& map, const Quad& left_px, double tol_m);

// The median height of an outline's interior (the middle 70 % of it, on a 15 x 15 grid);
// nullopt when fewer than 20 of those pixels have a height.
std::optional<double> interiorHeight(const stereo::HeightMap& map, const Quad& left_px);

// The band between side `side` of `inner` and the parallel side of `outer` (oneSideMovedOut):
// its mean width in pixels, and the fraction of it (15 x 3 samples over its middle, along 70 %
// of its length and at 30, 50 and 70 % across) within tol_m of the height `top`; NaN when fewer
// than 10 samples have a height.
struct LevelBand {
  double width_px = 0;
  double level = 0;
};
LevelBand bandAtLevel(const stereo::HeightMap& map, const Quad& inner, const Quad& outer, int side,
                      double top, double tol_m);

// `outer` is `inner` with one side moved outwards: two corners within 2 px of inner's, the other
// two on a side parallel (within 3 degrees) to inner's, and inner inside outer. Returns that
// side of inner (from corner i to i + 1), or -1.
int oneSideMovedOut(const Quad& inner, const Quad& outer);

// Parts of one cover (cut by a printed band or the spine) come out as separate coplanar
// rectangles sharing two collinear opposite sides and touching. Joins them into one book while
// the union passes the stereo checks; returns the merged list of kept matches.
std::vector<StereoMatch> mergeCoverParts(std::vector<StereoMatch> kept, const ViewResult& left,
                                         const cv::Mat& grey_L, const cv::Mat& grey_R,
                                         const camera::StereoCalibration& calib,
                                         const ChainOptions& o);

}  // namespace rovis::pipeline
