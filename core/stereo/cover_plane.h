#pragma once
// Depth of a book's top from its whole cover instead of its four corners.
//
// The corners come from intersections of Hough lines, a pixel or so off in each view, and at the
// desk's distance one pixel of disparity is about a centimetre of depth (f B / Z^2 with the
// simulated rig: 820 px * 0.12 m / (1 m)^2 = 98 px per metre). The cover itself is a plane with
// print on it: the plane that carries the left view's cover onto the right view's is found by
// maximising the correlation of the two over the cover's interior (direct, area-based stereo),
// and the right corners are the left corners carried over by that plane. The left corners stay
// where the left view's lines put them; only the depth along their rays changes.
//
// The plane has three parameters: the right-image displacement, along their epipolar lines, of
// left corners 0, 1 and 2 lifted onto it (corner 3 follows from the plane). Both views are
// smoothed a little first (sharp edges lock a bilinear correlation's optimum to whole pixels);
// a coarse scan of a common displacement is followed by a compass search on the three, in
// pixels, and Newton steps on a quadratic model of the correlation (so that the result does
// not depend on the search's path). docs/paper-notes.md, "Depth from the whole cover".
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"
#include "common/quad.h"
#include "stereo/book_stereo.h"

namespace rovis::stereo {

struct CoverPlaneOptions {
  bool enabled = true;
  int grid = 32;                 // samples per side of the cover's interior
  double inset = 0.1;            // fraction of the outline kept free at each border (the border
                                 // itself and what lies beyond it are at another depth)
  double smoothing_sigma_px = 0.8; // Gaussian blur of both views before they are compared
  double scan_px = 3.0;          // coarse scan of the common displacement, +- this
  double scan_step_px = 0.5;
  double final_step_px = 0.03;   // compass search down to this step
  int max_evaluations = 200;
  double max_shift_px = 6.0;     // no right corner may move further than this
  double min_contrast = 3.0;     // grey-level standard deviation of the left samples: a flat
                                 // cover has nothing to correlate
  double hidden_margin_px = 2.0; // around what hides the cover (refineCoverPlane's hidden_left)
  double min_visible = 0.3;      // of the samples, not hidden and inside both images
  double min_gain = 0.0;         // correlation gained over the corners' own plane
  void check() const;            // throws rovis::Error(kBadArgument)
};

struct CoverPlane {
  Quad ideal_right;             // left corners carried over by the plane (ideal right pixels)
  double ncc_before = 0, ncc_after = 0;
  double max_shift_px = 0;      // largest move of a right corner
  int evaluations = 0;
};

// The plane of the cover whose corners are `ideal_left` / `ideal_right` (corresponding, ideal
// pixels of calib), from the delivered grey images. Left samples inside any convex polygon of
// `hidden_left` (delivered left pixels: books lying on this one) are left out. nullopt when the
// cover is too flat, too few samples remain, the correlation does not improve by min_gain, or a
// corner would move more than max_shift_px: the corners' own depth stands then.
std::optional<CoverPlane> refineCoverPlane(const camera::StereoCalibration& calib,
                                           const cv::Mat& grey_L, const cv::Mat& grey_R,
                                           const Quad& ideal_left, const Quad& ideal_right,
                                           const CoverPlaneOptions& options,
                                           const std::vector<std::vector<cv::Point2d>>& hidden_left = {});

// Height above `desk` of the plane parallel to it that carries the left view's cover best onto
// the right view: the normalised correlation of the cover's interior (the fraction `inset` of the
// outline left out at each border), scanned over [lo_m, hi_m] in steps of step_m and refined by
// a parabola through the best step and its neighbours. Uses the left outline only, so a right
// outline with a side on a side face (whose corners triangulate too low) does not bias it.
// `ideal_left` in ideal pixels of calib. nullopt when the cover is too flat (grey-level standard
// deviation below min_contrast), too little of it lies inside both images, or the best
// correlation stays below min_ncc.
struct LevelCoverOptions {
  int grid = 20;
  double inset = 0.15;
  double step_m = 0.002;
  double min_contrast = 3.0;
  double min_ncc = 0.5;
};
std::optional<double> levelCoverHeight(const camera::StereoCalibration& calib,
                                       const cv::Mat& grey_L, const cv::Mat& grey_R,
                                       const Quad& ideal_left, const Plane& desk,
                                       double lo_m, double hi_m, const LevelCoverOptions& o = {});

}  // namespace rovis::stereo
