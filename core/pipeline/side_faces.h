#pragma once
// A book's visible side faces (page edges, spine) as evidence for its top face.
//
// Seen from above and in front, a book shows its top and one or two side faces, and an outline
// can run down a side face to the desk ("top + side"). Stereo cannot tell the two apart: the
// phantom corners lie on the top's lateral edges in both views and triangulate at the top's
// height, and near-horizontal lines carry no disparity. A box model can: a top face at height h
// above the desk implies where the bottom edges of its visible side faces are in the image (the
// top's near edges dropped onto the desk plane). For the true top face an edge is there (side
// face against desk); for "top + side" the predicted bottom lies on the empty desk beyond.
#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "camera/stereo_calibration.h"
#include "common/object_frame.h"
#include "pipeline/recognition_chain.h"
#include "stereo/book_stereo.h"

namespace rovis::pipeline {

// Fraction of the predicted side-face bottom edges (visible sides of the box whose top is
// `top`, standing on `desk`) backed by an image edge in the left view; 1 when no side face is
// visible enough to judge.
double sideFaceEvidence(const Corners3& top, const ViewResult& left,
                        const camera::StereoCalibration& calib, const stereo::Plane& desk,
                        const SideFaceOptions& so = {});

// Fraction of the predicted bottom edge of side face k of the box whose top is `top` backed by
// an image edge in the left view (sideFaceEvidence's test, one face); nullopt where that face
// looks away from the camera or is too thin in the image to judge.
std::optional<double> faceBottomEvidence(const Corners3& top, int k, const ViewResult& left,
                                         const camera::StereoCalibration& calib,
                                         const stereo::Plane& desk, const SideFaceOptions& so = {});

// The outlines "top + side face(s)" that the box whose top is `top` (world) and `top_left`
// (delivered left pixels, same corners) would produce: for each visible side face, and each
// pair of adjacent ones, the top outline with that side replaced by the face's bottom edge on
// the desk, cut by the neighbouring sides' lines (where Hough lines would meet).
std::vector<Quad> sideFaceOutlines(const Corners3& top, const Quad& top_left,
                                   const camera::StereoCalibration& calib,
                                   const stereo::Plane& desk, const SideFaceOptions& so = {});

// An outline whose visible side k is really the bottom of a side face, while the top face's
// near edge has no contrast (a dark spine under a dark cover band, light pages under a light
// cover): the top's height h is known from the far corners, so the top's near edge is side k's
// image line put on the desk plane and lifted by h. Accepted when the box's vertical edges at
// the lifted corners are seen and no side-face bottom lies below side k. Returns the corrected
// corresponding quads (ideal pixels), or nullopt.
struct LiftedTop {
  Quad ideal_left, ideal_right;
};
// Sides flagged in `on_desk` were measured on the desk in 3D (sideLineHeight, or the corners'
// own triangulation): they are lifted on that evidence alone, without the box's edges (a cast
// shadow on the desk below has an edge as a face bottom does; a face of the top's colour between
// lateral faces of its colour has no vertical edges). `only_side` >= 0: that side alone.
std::optional<LiftedTop> liftSideFaces(const Corners3& top, const Quad& ideal_left,
                                       const Quad& ideal_right, const ViewResult& left,
                                       const camera::StereoCalibration& calib,
                                       const stereo::Plane& desk, const SideFaceOptions& so = {},
                                       const std::array<bool, 4>& on_desk = {},
                                       int only_side = -1);

// An outline "top + side face" (ideal left pixels; side k on the face's bottom) that only the
// left view has: in the right view the top's lateral edge and the face's vertical edge below it
// are not collinear (the baseline turns one against the other), so no right outline runs along
// both. The top's height is that of the level plane that carries the outline's far half (on the
// top whatever the face) best onto the right view (stereo/cover_plane.h, levelCoverHeight,
// between lo_m and hi_m); side k is then lifted as in liftSideFaces and accepted on the same
// evidence, inside the outline. The right quad is the lifted top projected into the right view.
// With measure_support, the face's bottom is put on the surface measured just beyond side k
// (the desk, or a lower book) rather than on `desk` (for a desk plane measured in stereo, which
// can be degrees off). With `cache` (one per pair), heights correlated for quads met before are
// reused.
struct LiftCache {
  std::vector<std::pair<Quad, std::optional<double>>> tops, grounds;
};
std::optional<LiftedTop> liftLeftOutline(const Quad& ideal_left, int k, const cv::Mat& grey_L,
                                         const cv::Mat& grey_R, const ViewResult& left,
                                         const camera::StereoCalibration& calib,
                                         const stereo::Plane& desk, double lo_m, double hi_m,
                                         const SideFaceOptions& so = {}, bool measure_support = false,
                                         LiftCache* cache = nullptr);

// Height above `desk` of the edge that side k of a pair of corresponding outlines (ideal pixels,
// left and right) is in 3D: where the left ray through the side's midpoint meets the plane that
// the right outline's side k spans with the right camera. A top's side lies at the top's height;
// the bottom edge of a side face that an outline runs down to ("top + side face") lies on the
// desk, while the outline's corners, on the top's lateral edges, triangulate at the top's height.
// nullopt where the side runs within asin(min_sin) of the epipolar line (a side along it has no
// disparity of its own) or the ray runs parallel to the plane. F: calib.fundamental(), which
// the callers have at hand.
std::optional<double> sideLineHeight(const Quad& ideal_left, const Quad& ideal_right, int k,
                                     const camera::StereoCalibration& calib, const cv::Matx33d& F,
                                     const stereo::Plane& desk, double min_sin);

// A cover part taken for the top: a spine band printed along the cover has the colour of the
// spine below it, so the top's border there has no contrast and the outline stops at the band.
// The box model still sees the book: the side face's bottom on the desk (against the desk it
// has contrast) lies where the top's true side, dropped by the top's height, puts it. For each
// visible side k whose own predicted face bottom is not backed (at most max_below_evidence),
// side k is moved outwards in the top's plane to the offset whose face bottom is backed best;
// kept when that is at least min_extend_evidence and the lateral sides' image lines are backed
// along the extension. Returns the corrected corresponding quads (ideal pixels), or nullopt.
std::optional<LiftedTop> extendToSideFaces(const Corners3& top, const Quad& ideal_left,
                                           const Quad& ideal_right, const ViewResult& left,
                                           const camera::StereoCalibration& calib,
                                           const stereo::Plane& desk, const SideFaceOptions& so = {});

}  // namespace rovis::pipeline
