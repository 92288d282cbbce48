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
#include <optional>
#include <vector>

#include "camera/stereo_calibration.h"
#include "common/object_frame.h"
#include "pipeline/recognition_chain.h"
#include "stereo/book_stereo.h"

namespace rovis::pipeline {

struct SideFaceOptions {
  double min_band_px = 3.0;   // a side face thinner than this in the image says nothing
  double search_px = 1.5;     // the bottom edge must be within this of its prediction
  double search_fraction = 0.15; // ... or within this fraction of the face's image height
  double min_gradient = 6.0;  // grey levels per pixel across the bottom edge
  // liftSideFaces: the box's vertical edges must be backed over this fraction, the desk below
  // the supposed bottom edge over at most that one.
  double min_lift_evidence = 0.6;
  double max_below_evidence = 0.3;
  // extendToSideFaces: how far a side may move out (world, in the top's plane), in steps of
  // extend_step_m; the moved side's face bottom must be backed over min_extend_evidence, and the
  // lateral sides' extensions over min_lateral_evidence.
  double max_extend_m = 0.06;
  double extend_step_m = 0.002;
  double min_extend_evidence = 0.7;
  double min_lateral_evidence = 0.6;
};

// Fraction of the predicted side-face bottom edges (visible sides of the box whose top is
// `top`, standing on `desk`) backed by an image edge in the left view; 1 when no side face is
// visible enough to judge.
double sideFaceEvidence(const Corners3& top, const ViewResult& left,
                        const camera::StereoCalibration& calib, const stereo::Plane& desk,
                        const SideFaceOptions& so = {});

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
std::optional<LiftedTop> liftSideFaces(const Corners3& top, const Quad& ideal_left,
                                       const Quad& ideal_right, const ViewResult& left,
                                       const camera::StereoCalibration& calib,
                                       const stereo::Plane& desk, const SideFaceOptions& so = {});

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
