#pragma once
// The ROVIS object recognition and reconstruction chain (paper Fig. 4), one stereo pair (or one
// image) at a time: ROI -> boundary segmentation -> candidates -> classification -> sub-pixel
// corners -> stereo matching -> triangulation -> object frames.
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_calibration.h"
#include "pipeline/working_scale.h"
#include "classify/min_distance_classifier.h"
#include "features/book_candidates.h"
#include "roi/desk_geometry.h"
#include "roi/image_frame.h"
#include "roi/marker_roi.h"
#include "roi/stereo_desk.h"
#include "segmentation/boundary_segmentation.h"
#include "stereo/book_stereo.h"
#include "stereo/cover_plane.h"
#include "stereo/height_map.h"

namespace rovis::pipeline {

// The box model of a book on the desk (pipeline/side_faces.h): how its side faces are judged.
struct SideFaceOptions {
  double min_band_px = 3.0;   // a side face thinner than this in the image says nothing
  double search_px = 1.5;     // the bottom edge must be within this of its prediction
  double search_fraction = 0.15; // ... or within this fraction of the face's image height
  double min_gradient = 6.0;  // grey levels per pixel across the bottom edge
  // liftSideFaces: the box's vertical edges must be backed over this fraction, the desk below
  // the supposed bottom edge over at most that one.
  double min_lift_evidence = 0.6;
  double max_below_evidence = 0.3;
  // ... judged on vertical edges at least this long: a 2 cm book's are 8-10 px at the desk
  // (found / false with 10 px instead: scenes 1-100 270 / 19 against 271 / 18, seeds 101-200
  // 255 / 33 against 257 / 31; docs/paper-notes.md).
  double min_vertical_px = 5.0;
  // extendToSideFaces: how far a side may move out (world, in the top's plane), in steps of
  // extend_step_m; the moved side's face bottom must be backed over min_extend_evidence, and the
  // lateral sides' extensions over min_lateral_evidence.
  double max_extend_m = 0.06;
  double extend_step_m = 0.002;
  double min_extend_evidence = 0.7;
  double min_lateral_evidence = 0.6;
};

// How the 2D result of one view tells a book's top from a flat outline (view_books.h).
struct ViewSideFaceOptions {
  bool enabled = true;
  double min_px = 3.0;     // the face's bottom edge lies this far beyond the top's side ...
  double max_px = 80.0;    // ... at most (working pixels: a thick book seen steeply)
  // ... and at most this fraction of the top's extent across that side: a book is at most
  // about a third as thick as it is deep, which a view from 30 degrees above the desk or higher
  // shows at most half as high.
  double max_fraction = 0.5;
  double contrast = 0.35;  // its gradient at least this fraction of the side's own (median)
  double support = 0.7;    // over this fraction of the side's middle 70 %
  // Only below a side whose outward normal points "down" in the image (roi/image_down.h: from
  // the marker's homography, else towards the bottom of the image) by at least this cosine: the
  // camera sees the faces turned towards it. -1 = below any side (a view from above without the
  // marker, whose "down" points to the image centre).
  double min_facing = 0.2;
  // The face's bottom edge ends with the side: where the same edge runs on past either end of
  // the side (5-30 % of its length further) over more than this fraction, it is longer than the
  // book (the desk's grain or border, another object). 1 = no such test.
  double max_run_on = 0.4;
  void check() const;      // throws rovis::Error(kBadArgument)
};

struct ChainOptions {
  segmentation::BoundaryOptions boundary;
  features::FeatureOptions features;
  classify::ClassifierOptions classifier;  // the paper's means unless trained ones are loaded
  stereo::StereoOptions stereo;
  roi::DeskGeometry desk;
  // Images of another width are resampled to this one before the chain runs, and its results
  // mapped back (pipeline/working_scale.h): the pixel parameters here were chosen for it.
  // 0 = work at the delivered resolution.
  int working_width_px = 1024;
  // ... and for books of a given apparent size: the same parameters hold for a desk seen at
  // about desk_px_per_m pixels per metre (the simulated rig: f = 820 px at about 1 m), and a
  // camera nearer the desk, farther from it or with another lens sees books larger or smaller
  // (books found of 112 on scenes 1-40 with f = 650 px: 79 at 1024 px wide, 98 at 1292). With
  // the desk marker in the (left) image, the working width is the one at which the marker is
  // seen at that density (its less foreshortened pair of sides), when that differs from the
  // working width above by more than scale_dead_band, within [min, max_working_width_px].
  // 0 = off (as is working_width_px = 0).
  double desk_px_per_m = 820.0;
  double scale_dead_band = 0.15;
  int min_working_width_px = 512;
  int max_working_width_px = 2048;
  // Without an explicit ROI and with the desk marker out of view: the whole image is the ROI
  // (one photograph to examine) instead of an error (a stereo pair needs the desk plane).
  bool whole_image_without_marker = false;
  // A dark frame round the image (sensor readout, letter-boxing, rectification) is cut from the
  // ROI, whichever way the ROI was found (roi/image_frame.h).
  roi::FrameOptions frame;
  double roi_margin_px = 12.0;     // the desk polygon from the marker is grown by this
  // A stereo pair whose marker is not in both views: the desk plane, its homography and the
  // desk's extent are measured in the pair itself (roi/stereo_desk.h); with an explicit ROI only
  // the plane and the homography. enabled = false: such a pair fails as the paper's chain does
  // (kNotFound: the marker is needed), or runs without a desk plane with an explicit ROI.
  roi::StereoDeskOptions stereo_desk;
  // Two outlines overlapping by more than this fraction of the smaller one describe one object
  // (inner cover frames, duplicates) unless stereo puts them on different planes.
  double max_overlap = 0.5;
  double same_plane_m = 0.006;     // planes closer than this are the same surface
  // The 2D recognition of one view (recognizeView): an outline is a book only where the view
  // shows a side face beyond it (pipeline/view_books.h, hasSideFace). Simulated scenes 1-40,
  // books found of 112 / false detections: 76 / 55 without the test, 84 / 34 with it; at 60 lx
  // 70 / 56 and 70 / 39 (docs/paper-notes.md). Off for flat objects, and for a desk seen
  // straight from above with the marker in view (README, "other views of the desk"); without
  // the marker the desk's own border is then an outline without a side face.
  ViewSideFaceOptions view_side_face;
  // The side faces of the books' boxes, in the stereo selection (pipeline/side_faces.h).
  SideFaceOptions side_faces;
  // Books have thickness: with the desk plane known (marker seen in both views), every top-face
  // corner must lie at least this high above it. Rejects sheets of paper, shadows and outlines
  // that run down a book's side face to the desk.
  double min_height_above_desk_m = 0.005;
  double max_height_above_desk_m = 0.40;  // a stack of books, not something in the air
  double max_tilt_deg = 10.0;  // between a book's top and the desk plane
  // An outline within this of the "top + side face" outline that another book's box predicts
  // is that book's side face, not a book (pipeline/side_faces.h).
  double side_face_match_px = 4.0;
  // ... predicted also from the other book's level top (levelTop) where the outline has none of
  // its own ("top + side face" corners on the desk) and the two are compared on their corners
  // (book_selection.cpp).
  bool face_from_level_top = true;
  // ... and only when the smaller outline's box explains the side faces clearly better than the
  // larger outline's own box (by this much of sideFaceEvidence): a cover frame inset by about a
  // side face's height would otherwise replace its cover.
  double side_face_margin = 0.2;
  // ... or when one of the larger outline's sides lies lower than (1 - side_line_drop) times the
  // top's height above the desk in 3D (side_faces.h, sideLineHeight), measured on sides at least
  // asin(side_line_min_sin) off the epipolar lines (above 1: never measured). In near-ties of
  // the rank, an outline with such a side goes after one without.
  double side_line_drop = 0.5;
  double side_line_min_sin = 0.15;
  // An outline that holds two disjoint outlines, each with side-face evidence better than its own
  // by side_face_margin and together over 0.6 of its area, is no book: two books' borders joined
  // across the gap between them (book_selection.cpp).
  bool drop_two_book_outlines = true;
  // The side-face steps (book_selection.cpp: a band moved out to its face bottom, a face bottom
  // lifted to the top's edge) predict edges from the top's height. A flat top whose corners lie
  // further apart in height than this has a corner off in one view (a right outline down a side
  // face triangulates low); those steps then take the height of the plane parallel to the desk
  // that carries the left cover best onto the right view (stereo/cover_plane.h,
  // levelCoverHeight). 1 px of disparity is about 1 cm of depth at the desk.
  double level_cover_spread_m = 0.015;
  // The selection (selectBooks) compares side-face evidence and predicts "top + side face"
  // outlines on two matches' level tops where both have one (levelTop: the height of the level
  // plane that carries the cover onto the right view, levelCoverHeight over a grid of this many
  // samples per side), else on their corners' heights: a top whose border lies a pixel or two
  // off in one view (its side face's outer edge) triangulates a centimetre low and then explains
  // its own side faces worse than "top + side face" does. Matches whose corners spread by more
  // than level_cover_spread_m get no level top. 0: the corners' heights always. 8 against 20 and
  // 12 samples, and the rules' history: docs/paper-notes.md (fifteenth session).
  int selection_level_grid = 8;
  // Outlines of one book whose edge evidence (both views) is within this fraction are ordered by
  // their side-face evidence when it differs by more than rank_tie_side_margin
  // (book_selection.cpp).
  double rank_tie_fraction = 0.03;
  double rank_tie_side_margin = 0.2;
  // An outline and the one with a side moved outwards, parallel (a printed band inside a cover
  // and the border beyond it), within this fraction of edge evidence: the larger one first
  // (book_selection.cpp; in the 2D result view_books.h, nestedTiesLargerFirst). 0 = off.
  double nested_tie_fraction = 0.05;
  // ... also beyond a side whose face the camera sees, when stereo measures the outer outline's
  // moved side at its top's height (sideLineHeight, within same_plane_m): a band printed along
  // the cover, not the bottom of the face below the side, which lies on the desk or on the book
  // below.
  bool nested_tie_by_height = true;
  // ... and only where a face below the side, down to the outer line, would be this many times
  // as tall as the inner top lies above the desk.
  double nested_tie_face_factor = 2.0;
  // The inner outline's area against the outer's: above 0.8 of it for a side whose face the camera
  // does not see; above this where stereo puts the outer line on the top (a wide printed band;
  // at most 0.8).
  double nested_tie_min_area = 0.6;
  // Two overlapping books on different planes are a stack only if the upper one's side faces are
  // seen ending on the lower one's top over at least this fraction (see book_selection.cpp)...
  double min_stack_evidence = 0.5;
  // ... and if they overlap by at most this fraction of the smaller one in the left image: more
  // is one book matched at two heights (a second right partner, a variant of its outline), not
  // a book on a book, whose lower one would be hidden more than the 30 % a book may be. Scenes
  // 1-100 found / false at 0.5 / 0.7 / 0.8 / 0.9: 273 / 11, 274 / 11, 272 / 13, 271 / 14
  // (seeds 101-200: 261 / 23, 262 / 23, 262 / 24, 262 / 24; the VTK renderer's 1-100:
  // 259 / 17, 259 / 17, 259 / 17, 258 / 19).
  double max_stack_overlap = 0.7;
  // A left outline without a right partner may have one side on the wrong line in one view;
  // that side is taken from the other view when it moves by at most this (0 = never;
  // book_selection.h, repairOneSide).
  double repair_max_shift_px = 20.0;
  // ... and a left outline whose best right partner fits the shape but cannot lie on the desk
  // (a corner below min_height_above_desk_m, the top tilted more than max_tilt_deg: one side a
  // few pixels off in one view moves a thin book's corner by a centimetre in depth) is repaired
  // the same way, by at most this (0 = never). A larger shift puts the side on another border
  // (a side face's bottom, a neighbour), whose repaired top then competes with the book's own
  // outline. Found / false at 4 / 6 / 8 / 12 / 20 px: scenes 1-100 277 / 10, 278 / 9, 279 / 9,
  // 279 / 9, 277 / 11; the VTK renderer's 1-100 263 / 17, 263 / 17, 263 / 17, 263 / 18,
  // 262 / 19; seeds 101-200 267 / 21 at every one (none: 277 / 10, 261 / 16, 263 / 23;
  // docs/paper-notes.md).
  double repair_implausible_max_shift_px = 8.0;
  // ... and such a repair is kept only when the repaired top lies within this of the desk plane
  // (the repair puts the moved side through the plane parallel to the desk; a top still tilted
  // has another side off). Seeds 101-200 267 / 21 -> 267 / 19 found / false, the VTK renderer's
  // 1-100 263 / 17 -> 264 / 16, scenes 1-100 unchanged at 279 / 9; 5 degrees: 267 / 20, 279 / 9.
  double repair_implausible_max_tilt_deg = 3.0;
  // A left outline whose right partners all fail the rectangle, and the repair too, because both
  // views outline "top + side face" (a dark cover's border against its dark spine; the face's
  // bottom on the desk taken instead): where one side's two corners triangulate onto the desk
  // and the other two above it, that side is lifted to their height in both views (side_faces.h,
  // liftSideFaces) and the pair kept where it then lies on the desk. Seeds 201-300 256 / 23 ->
  // 257 / 22 found / false, the other six sets of scripts/measure_sets.sh unchanged.
  bool lift_failed_pairs = true;
  // A "top + side face" outline that only the left view has (the right view's outline bends
  // where the top's lateral edge meets the face's vertical edge) is lifted to its top with the
  // height of its far half correlated between the views (side_faces.h, liftLeftOutline).
  bool lift_left_only = true;
  // A chosen top whose cover is too flat to correlate (ChainOptions::cover_plane cannot refine
  // it) and that tilts more than this against the desk has a side on the wrong line in one
  // view; the one-side repair (repairOneSide) replaces it where the repaired top lies within
  // this of the desk and that halves the tilt (book_refinement.cpp, levelFlatCover). Books lie
  // flat; one on a book's edge tilts by up to max_tilt_deg, and keeps its tilt unless another
  // side is backed by the image's edges where a level top would have it. 90 = never.
  double flat_cover_max_tilt_deg = 3.0;
  // After the books are chosen, look again for books they partly hide (pipeline/occluded_books.h).
  bool find_occluded = true;
  // ... where an outline found so replaces a chosen one inside it in its plane (a part of its
  // cover) only when that is smaller than this fraction of its area. A book hidden by up to 30 %
  // shows up to about 0.8 of its top as its seen part (0.6 until the seventeenth session lost
  // those hidden by less than a third: docs/paper-notes.md).
  double max_part_area = 0.8;
  // How far a chosen book's side faces are taken to hide what lies below it: down to the desk,
  // but at most this (a book lying on another shows them only down to that one).
  double occluder_max_drop_m = 0.03;
  // ... where a chosen book that a higher one lies against, and no lower one, is a part of an
  // outline running under the higher one when it lies inside it within this (in [4, 50]; 4 px
  // for the other chosen books): it may be the seen part of a book under the higher one, its
  // right outline a side face off (pipeline/occluded_books.cpp).
  double seen_part_tolerance_px = 10.0;
  // A chosen book whose top lies under higher ones over more than this fraction of its area
  // cannot be both where it was found and seen as it was (pipeline/occluded_books.h,
  // dropImpossibleStacks); the search for hidden books allows max_hidden_area in the image.
  double max_covered = 0.6;
  // Heights of the surfaces in the pair (stereo/height_map.h), with the desk plane known: an
  // outline whose surface runs on beyond one of its sides over more than max_surface_beyond of
  // that side's strip is a part of a larger surface (a cover's print, a part cut by a band), not
  // a book (level_surfaces.h, surfaceBeyond; same_plane_m is the tolerance). 1 = off.
  stereo::HeightMapOptions height_map;
  double max_surface_beyond = 0.85;
  // A chosen outline is widened to the border over bands at its level (cover_parts.h) where one
  // of its sides moved out reaches it, and with this also where two adjacent ones do (a frame
  // printed inside the cover whose outer edge two sides took), unless the outline's own box puts
  // "top + side faces" there (a thin book's faces lie within same_plane_m of its top). VTK
  // renders 1-100: 266 / 14 -> 268 / 12 found / false (docs/paper-notes.md, fifteenth session).
  bool widen_two_sides = true;
  // ... and, for one side moved out beyond a side whose face the camera does not see, also where
  // the dense heights miss the band (a band of 1.5-3 cm thick books lies 1-2 px of the height
  // map's disparity above the desk) but stereo measures the outer side itself (sideLineHeight)
  // within half of same_plane_m of both tops' heights: the border of a band on the top, not a
  // line on the desk beyond it (docs/paper-notes.md, nineteenth session). Where a face is seen,
  // a line just beyond the side can be the face's cover board and is left to the dense heights,
  // but for the next.
  bool widen_by_side_height = true;
  // ... beyond a side whose face the camera sees, also where the outer side lies less than
  // 1.5 same_plane_m below the top (the cover board's edge on the face) and the box model
  // prefers the outer outline: a face bottom clearly seen below its side (side_faces.h,
  // faceBottomEvidence, above 1 - max_below_evidence) and by side_face_margin more than below
  // the chosen one's. A band without texture beside a face without texture, whose dense heights
  // run down to the desk across both (scene 93). Scenes 1-100 282 / 6 -> 283 / 5, noise seed
  // 1000 278 / 11 -> 279 / 10, the 60 dark pairs 135 / 28 -> 136 / 27, the other four sets the
  // same (docs/paper-notes.md, twenty-first session).
  bool widen_over_seen_faces = true;
  // ... and to the left view's "top + side face" outlines where the side moved out is one whose
  // face the camera does not see.
  bool widen_unseen_face_outlines = true;
  // ... also where the outline out to the border overlaps a chosen book on another plane (one
  // book lying on the other) that the chosen outline overlaps already: the selection let the two
  // overlap as a stack.
  bool widen_over_stacks = true;
  // ... and an outline whose interior lies lower than its top (by half the top's height, at least
  // 9 mm) over more than this fraction is no book (level_surfaces.h, interiorBelow; cover_parts.h,
  // dropCoverParts). 1 = off. Not 0.2: in low light the dense heights of a dark cover run down
  // to the desk in streaks over 26-29 % of some books' interiors (docs/paper-notes.md, eighth
  // session).
  double max_interior_below = 0.3;
  // Without a desk plane, each chosen outline's surface beyond its sides is judged against its
  // own top (the same rule; a print on a flat surface is dropped), matched from this far below
  // its top to this far above it.
  double no_desk_depth_below_m = 0.15;
  double no_desk_depth_above_m = 0.05;
  // ... and only where the surface has texture of its own (stereo::HeightMapOptions::min_texture):
  // beyond a book on a plain desk the matcher would carry the book's border across the desk.
  double no_desk_min_texture = 2.0;
  // Each chosen book's sides fitted again to the edges between its corners, in both views,
  // before its depth is refined (book_refinement.h, fitBookSides): a Hough line is fitted to
  // all its edges across the ROI. Scenes 1-100 mean Psi error 0.15 -> 0.10 degrees, position
  // 1.11 -> 1.05 mm; seeds 101-200 0.16 -> 0.11 degrees, 1.02 -> 0.92 mm, the same books found.
  // The closed-loop sweep (docs/evaluation): 1.22 -> 1.07 mm, 0.19 -> 0.15 degrees, but 438 ->
  // 434 books found: outlines with a side 6-8 px off, on another edge, follow that edge and
  // pass the 8 px of "found" (corners moved by at most 1 px instead: 435).
  bool fit_sides = true;
  // Each chosen book's depth from its whole cover (stereo/cover_plane.h): the right corners are
  // the left ones carried over by the plane that correlates the covers best.
  stereo::CoverPlaneOptions cover_plane;
  // The desk plane from the marker (both views): the plane through its four triangulated
  // corners, or the plane that correlates the marker's interior best between the views (with
  // the cover_plane options; the corners' plane where that fails). The corners lie 0.4 px inside
  // the marker's true corners at 500 lx and 0.6-0.8 px at 900 lx (blur and gamma move a dark
  // square's border inwards, over-exposure clipping more), by slightly different amounts in the
  // two views, and over the 8 cm marker that tilts the plane: scenes 1-100, mean (max) tilt
  // from the true desk 0.23 (0.43) degrees at 500 lx, 1.09 (1.41) at 900 lx, 5.7 mm of height
  // at the desk's centre; correlated 0.14 and 0.17 degrees, 0.7 mm.
  // The correlation is used where the marker is over-exposed in either view: more than
  // correlate_marker_clipped of its quad (grown by 20 %) at 250 grey levels or more (core/sim
  // and the VTK renders: none at 500 lx, 38-43 % from 700 lx on; > 1: never), or always with
  // correlate_marker_plane. Scenes 1-100 at 900 lx 243 / 26 -> 274 / 12 found / false, the
  // sweep's closed loop 444 / 67 -> 453 / 63 (bright band 50 -> 57 of 63), 500 lx unchanged;
  // the VTK renders at 1000 lx 255 / 23 -> 252 / 26 (their corners do not tilt the plane there).
  // Always (correlate_marker_plane): the VTK renders at 500 lx 259 / 17 -> 250 / 19 and a
  // 21 mm error in the sweep at 23 lx (docs/paper-notes.md, eleventh session).
  double correlate_marker_clipped = 0.05;
  bool correlate_marker_plane = false;

  void check() const;  // throws rovis::Error(kBadArgument)
};

struct Book2D {
  Quad corners;                       // top-left first, clockwise (delivered pixels)
  features::Candidate candidate;      // the Hough outline it came from
  classify::BookFeatures features;
  classify::Decision decision;
};

struct ViewResult {
  ImageRoi roi;
  std::optional<roi::MarkerDetection> marker;
  segmentation::Segmentation segmentation;
  std::vector<features::Candidate> candidates;  // all of N_#
  bool candidates_truncated = false;
  // The edge evidence along the segmentation's lines the candidates were found with (the
  // search under occluders reuses it); working pixels, so reset in delivered results.
  std::shared_ptr<const features::LineSupport> line_support;
  std::vector<Book2D> positives;  // classified as books, duplicates removed
  std::vector<Book2D> books;      // 2D result (recognizeView only; view_books.h)
};

struct Book3D {
  int id = 0;
  Quad corners_left, corners_right;  // delivered pixels, corresponding corners
  Corners3 corners_world;
  ObjectFrame frame;
  double confidence = 0;             // classifier confidence of the left outline
  double epipolar_px = 0, reprojection_px = 0, ncc = 0;
  std::optional<double> height_above_desk_m;  // mean corner height, when the desk plane is known
  // Another reported book lies on this one (higher, their tops overlapping seen from above the
  // desk): the arm has to move that one first. Known only with the desk plane
  // (pipeline/occluded_books.h, markBooksUnderOthers).
  bool under_another = false;
};

// Where a stereo pair's desk plane and ROIs came from.
enum class DeskSource {
  kNone,    // an explicit ROI without the marker: no desk plane
  kMarker,  // the desk marker in both views (the paper's way)
  kStereo,  // measured in the pair itself (roi/stereo_desk.h)
};
const char* deskSourceName(DeskSource s);  // "none", "marker", "stereo"

struct StereoResult {
  ViewResult left, right;
  std::optional<stereo::Plane> desk_plane;
  DeskSource desk_source = DeskSource::kNone;
  std::optional<roi::StereoDesk> stereo_desk;  // with DeskSource::kStereo (working-scale free)
  // The width the chain ran at (0 = delivered): chainWorkingWidth, or for a stereo pair without
  // the marker the one the desk measured in stereo asks for (recognizeStereo).
  int working_width_px = 0;
  std::vector<Book3D> books;
  // Chosen left outlines (delivered pixels) that were not reported because the surface runs on
  // beyond one of their sides (ChainOptions::max_surface_beyond): parts of a cover.
  std::vector<Quad> dropped_parts_left;
};

// The width the chain works at for an image (delivered pixels, grey or BGR): working_width_px,
// or the one that brings the desk marker to desk_px_per_m (see ChainOptions). Without the
// marker, recognizeStereo may then choose another from the desk it measures in stereo.
int chainWorkingWidth(const cv::Mat& image, const ChainOptions& options);

// The result's world coordinates taken into another world, X' = T X (T rigid): the books'
// corners and frames (Euler angles recomputed), the desk plane and the stereo desk. What a
// calibration in the left camera's frame gives, moved into the robot base by the rig's pose
// (a hand-eye calibration found later), or back (rovis-cli demo --camera-world).
void transformWorld(StereoResult* result, const cv::Matx44d& T);

// ROI from an explicit rectangle or, without one, from the desk marker (throws
// rovis::Error(kNotFound) when the marker is not in view, unless whole_image_without_marker).
// Either way without the image's dark frame (options.frame; kNotFound when the ROI lies in it).
ImageRoi findRoi(const cv::Mat& grey, const std::optional<cv::Rect>& explicit_roi,
                 const ChainOptions& options, std::optional<roi::MarkerDetection>* marker);

// The ROIs of a stereo pair (grey images of the calibration's size): from the marker when both
// views see it, else from the desk measured in stereo (ChainOptions::stereo_desk), else as
// findRoi does. An explicit ROI is used in both views. Throws like findRoi, the kNotFound
// message then saying why the stereo desk failed too.
struct StereoRois {
  ImageRoi left, right;
  std::optional<roi::MarkerDetection> marker_left, marker_right;
  DeskSource source = DeskSource::kNone;
  std::optional<roi::StereoDesk> stereo_desk;
};
StereoRois findStereoRois(const cv::Mat& grey_L, const cv::Mat& grey_R,
                          const camera::StereoCalibration& calib,
                          const std::optional<cv::Rect>& explicit_roi, const ChainOptions& options);

// One image at the chain's working resolution (pipeline/working_scale.h) with its ROI found
// there: what the closed loop and the quality surface work on, so that the thresholds they
// choose are those the chain then applies. Throws like findRoi.
struct WorkingView {
  WorkingScale scale;
  cv::Mat image;  // resampled (or the delivered image itself)
  ImageRoi roi;   // working pixels
  std::optional<roi::MarkerDetection> marker;  // working pixels
};
WorkingView workingView(const cv::Mat& image, const std::optional<cv::Rect>& explicit_roi,
                        const ChainOptions& options);

// The left image of a stereo pair as workingView gives it, its ROI found as recognizeStereo
// finds it (findStereoRois: the desk measured in stereo when the marker is not in both views).
WorkingView stereoWorkingView(const cv::Mat& left, const cv::Mat& right,
                              const camera::StereoCalibration& calib,
                              const std::optional<cv::Rect>& explicit_roi,
                              const ChainOptions& options);

// Classifies `candidates` and appends the books among them to v->positives, skipping outlines
// near-identical to a positive already there.
void appendPositives(ViewResult* v, const std::vector<features::Candidate>& candidates,
                     const ChainOptions& options);

// 2D recognition of one image.
ViewResult recognizeView(const cv::Mat& image, const std::optional<cv::Rect>& explicit_roi,
                         const ChainOptions& options);

// Full chain on a stereo pair. Throws rovis::Error on bad input (sizes that differ from each
// other or from the calibration, bad calibration, ROI outside the image, marker not in view).
StereoResult recognizeStereo(const cv::Mat& left, const cv::Mat& right,
                             const camera::StereoCalibration& calib,
                             const std::optional<cv::Rect>& explicit_roi,
                             const ChainOptions& options);

}  // namespace rovis::pipeline
