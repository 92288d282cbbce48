#include "pipeline/recognition_chain.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "pipeline/book_refinement.h"
#include "pipeline/book_selection.h"
#include "pipeline/cover_parts.h"
#include "pipeline/marker_plane.h"
#include "pipeline/occluded_books.h"
#include "pipeline/view_books.h"
#include "pipeline/working_scale.h"

namespace rovis::pipeline {

void ChainOptions::check() const {
  boundary.check();
  features.check();
  classifier.check();
  stereo.check();
  desk.check();
  cover_plane.check();
  height_map.check();
  frame.check();
  if (!(max_surface_beyond > 0 && max_surface_beyond <= 1))
    throw Error(ErrorCode::kBadArgument, "the surface beyond a book's side must be a fraction in (0, 1]");
  if (!(roi_margin_px >= 0)) throw Error(ErrorCode::kBadArgument, "ROI margin must be >= 0");
  if (!(max_overlap > 0 && max_overlap <= 1) || !(max_covered > 0 && max_covered <= 1) ||
      !(max_stack_overlap > 0 && max_stack_overlap <= 1))
    throw Error(ErrorCode::kBadArgument, "max overlap, max stack overlap and max covered must be in (0, 1]");
  view_side_face.check();
  if (!(same_plane_m > 0) || !(min_height_above_desk_m >= 0) ||
      !(max_height_above_desk_m > min_height_above_desk_m) || !(max_tilt_deg > 0 && max_tilt_deg <= 90) || !(side_face_match_px > 0) ||
      !(rank_tie_fraction >= 0 && rank_tie_fraction < 1) || !(rank_tie_side_margin >= 0) ||
      !(nested_tie_fraction >= 0 && nested_tie_fraction < 1) ||
      !(repair_max_shift_px >= 0) || !(repair_implausible_max_shift_px >= 0) ||
      !(repair_implausible_max_tilt_deg >= 0) ||
      !(level_cover_spread_m > 0))
    throw Error(ErrorCode::kBadArgument, "plane tolerances must be positive");
  if (!(max_part_area > 0 && max_part_area <= 1))
    throw Error(ErrorCode::kBadArgument, "max_part_area must be a fraction in (0, 1]");
  if (!(seen_part_tolerance_px >= 4 && seen_part_tolerance_px <= 50))
    throw Error(ErrorCode::kBadArgument, "seen_part_tolerance_px must be in [4, 50] pixels");
  if (!(nested_tie_face_factor > 0) || !(nested_tie_min_area > 0 && nested_tie_min_area <= 0.8))
    throw Error(ErrorCode::kBadArgument,
                "nested_tie_face_factor must be positive and nested_tie_min_area in (0, 0.8]");
  if (selection_level_grid != 0 && !(selection_level_grid >= 4 && selection_level_grid <= 100))
    throw Error(ErrorCode::kBadArgument, "selection_level_grid must be 0 (off) or in [4, 100]");
  if (!(flat_cover_max_tilt_deg >= 0 && flat_cover_max_tilt_deg <= 90))
    throw Error(ErrorCode::kBadArgument, "flat_cover_max_tilt_deg must be in [0, 90] (90: never)");
  if (!(correlate_marker_clipped >= 0))
    throw Error(ErrorCode::kBadArgument, "correlate_marker_clipped must be a fraction >= 0 (above 1: never)");
  if (!(max_interior_below > 0 && max_interior_below <= 1))
    throw Error(ErrorCode::kBadArgument, "max_interior_below must be in (0, 1]");
  if (!(side_line_drop > 0 && side_line_drop <= 1) || !(side_line_min_sin >= 0))
    throw Error(ErrorCode::kBadArgument,
                "side_line_drop must be in (0, 1] and side_line_min_sin non-negative");
  if (!(working_width_px == 0 || (working_width_px >= 64 && working_width_px <= 8192)))
    throw Error(ErrorCode::kBadArgument, "working width must be 0 or in [64, 8192] pixels");
  if (!(desk_px_per_m >= 0) || !std::isfinite(desk_px_per_m) || !(scale_dead_band >= 0) ||
      !(min_working_width_px >= 64 && max_working_width_px >= min_working_width_px &&
        max_working_width_px <= 8192))
    throw Error(ErrorCode::kBadArgument, "the desk's pixel density and working widths must be "
                                         "positive, with the minimum width below the maximum");
}

namespace {

// The ROI without the image's dark frame; throws rovis::Error(kNotFound) when little is left.
ImageRoi inContent(ImageRoi r, const cv::Rect& content, const cv::Size& image) {
  r.content = content;
  if (content == cv::Rect(cv::Point(0, 0), image)) return r;
  const cv::Rect inside = r.rect & content;
  const bool masked = !r.mask.empty();
  if (inside.width >= 16 && inside.height >= 16) {
    if (masked) r.mask = r.mask(inside - r.rect.tl()).clone();
    r.rect = inside;
    if (!masked || cv::countNonZero(r.mask) >= 256) return r;
  }
  throw Error(ErrorCode::kNotFound, "the region of interest lies in the image's dark frame");
}


std::string markerMissing(const ChainOptions& o) {
  return "desk marker (ArUco 4x4 id " + std::to_string(o.desk.marker_id) + ") not in view";
}

ImageRoi roiFor(const cv::Mat& grey, const std::optional<cv::Rect>& explicit_roi,
                const std::optional<roi::MarkerDetection>& marker, const ChainOptions& o) {
  auto found = [&]() -> ImageRoi {
    if (explicit_roi) return roi::explicitRoi(*explicit_roi, grey.size());
    if (!marker && o.whole_image_without_marker) return roi::explicitRoi({0, 0, grey.cols, grey.rows}, grey.size());
    if (!marker)
      throw Error(ErrorCode::kNotFound,
                  markerMissing(o) + ": turn the camera towards the desk or give an explicit ROI");
    return roi::deskRoi(*marker, o.desk, grey.size(), o.roi_margin_px);
  };
  return inContent(found(), roi::contentArea(grey, o.frame), grey.size());
}

}  // namespace

namespace {

// Options, calibration and the two images' sizes; throws rovis::Error naming the problem.
void checkStereoInput(const cv::Mat& left, const cv::Mat& right,
                      const camera::StereoCalibration& calib, const ChainOptions& o) {
  o.check();
  calib.check();
  if (left.empty() || right.empty()) throw Error(ErrorCode::kBadImage, "empty stereo image");
  if (left.size() != right.size())
    throw Error(ErrorCode::kBadImage, "left and right images differ in size (" +
                                          std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                                          " vs " + std::to_string(right.cols) + "x" +
                                          std::to_string(right.rows) + ")");
  if (left.size() != calib.image_size)
    throw Error(ErrorCode::kBadImage,
                "images are " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                    " but the calibration is for " + std::to_string(calib.image_size.width) + "x" +
                    std::to_string(calib.image_size.height));
}

// The working scale for an image (delivered pixels), with the marker looked for in it to choose
// the scale: when the chain then works at the delivered resolution, it need not look again.
struct ChosenScale {
  int width = 0;  // chainWorkingWidth
  WorkingScale scale;
  std::optional<roi::MarkerDetection> marker;
  bool looked = false;
  // The left marker for stereoRois / roiFor, or null when the chain must look for it itself.
  const std::optional<roi::MarkerDetection>* known() const {
    return looked && scale.identity() ? &marker : nullptr;
  }
};

// The working width at which a square of side `side_m` on the desk, seen with these four
// corners (delivered pixels), has desk_px_per_m along its less foreshortened pair of sides.
int widthForSquare(const cv::Mat& image, const std::array<cv::Point2d, 4>& c, double side_m,
                   const ChainOptions& o) {
  const double pair_a = 0.5 * (cv::norm(c[1] - c[0]) + cv::norm(c[3] - c[2]));
  const double pair_b = 0.5 * (cv::norm(c[2] - c[1]) + cv::norm(c[0] - c[3]));
  const double px_per_m = std::max(pair_a, pair_b) / side_m;
  if (!(px_per_m > 0)) return o.working_width_px;
  const double wanted = image.cols * o.desk_px_per_m / px_per_m;
  const double base = o.working_width_px > 0 ? o.working_width_px : image.cols;
  if (std::abs(wanted / base - 1) <= o.scale_dead_band) return o.working_width_px;
  return static_cast<int>(std::lround(std::clamp(wanted, static_cast<double>(o.min_working_width_px),
                                                 static_cast<double>(o.max_working_width_px))));
}

int widthFor(const cv::Mat& image, const std::optional<roi::MarkerDetection>& marker,
             const ChainOptions& o) {
  if (!marker) return o.working_width_px;
  std::array<cv::Point2d, 4> c;
  for (int k = 0; k < 4; ++k) c[k] = marker->corners[k];
  return widthForSquare(image, c, o.desk.marker_size_m, o);
}

ChosenScale chooseScale(const cv::Mat& image, const ChainOptions& o) {
  // 0: the delivered resolution, whatever the desk looks like.
  if (!(o.desk_px_per_m > 0) || o.working_width_px == 0 || image.empty())
    return {o.working_width_px, WorkingScale(image.size(), o.working_width_px), std::nullopt, false};
  std::optional<roi::MarkerDetection> marker =
      roi::detectMarker(segmentation::toGrey(image), o.desk.marker_id);
  const int width = widthFor(image, marker, o);
  return {width, WorkingScale(image.size(), width), std::move(marker), true};
}

}  // namespace

int chainWorkingWidth(const cv::Mat& image, const ChainOptions& o) {
  return chooseScale(image, o).width;
}

const char* deskSourceName(DeskSource s) {
  switch (s) {
    case DeskSource::kMarker: return "marker";
    case DeskSource::kStereo: return "stereo";
    case DeskSource::kNone: break;
  }
  return "none";
}

void transformWorld(StereoResult* r, const cv::Matx44d& T) {
  const cv::Matx33d R = T.get_minor<3, 3>(0, 0);
  const cv::Vec3d t(T(0, 3), T(1, 3), T(2, 3));
  auto point = [&](const cv::Vec3d& X) { return cv::Vec3d(R * X + t); };
  auto plane = [&](cv::Vec3d* n, double* d) {  // n . X = d -> (R n) . X' = d + (R n) . t
    *n = R * *n;
    *d += n->dot(t);
  };
  for (Book3D& b : r->books) {
    for (cv::Vec3d& X : b.corners_world) X = point(X);
    b.frame = objectFrame(b.corners_world);
  }
  if (r->desk_plane) plane(&r->desk_plane->n, &r->desk_plane->d);
  if (r->stereo_desk) {
    roi::StereoDesk& d = *r->stereo_desk;
    plane(&d.n, &d.d);
    d.origin = point(d.origin);
    d.e1 = R * d.e1;
    d.e2 = R * d.e2;
  }
}

ImageRoi findRoi(const cv::Mat& grey, const std::optional<cv::Rect>& explicit_roi,
                 const ChainOptions& o, std::optional<roi::MarkerDetection>* marker) {
  *marker = roi::detectMarker(grey, o.desk.marker_id);
  return roiFor(grey, explicit_roi, *marker, o);
}

namespace {

// findStereoRois; known_left: the left view's marker already looked for in grey_L, or null;
// known_desk: the desk already measured in this pair (at another working scale: the plane is in
// world metres), or null.
StereoRois stereoRois(const cv::Mat& grey_L, const cv::Mat& grey_R,
                      const camera::StereoCalibration& calib,
                      const std::optional<cv::Rect>& explicit_roi, const ChainOptions& o,
                      const std::optional<roi::MarkerDetection>* known_left,
                      const roi::StereoDesk* known_desk = nullptr) {
  StereoRois r;
  r.marker_left = known_left ? *known_left : roi::detectMarker(grey_L, o.desk.marker_id);
  // Where the left view has the marker, the right view's is looked for where the left one
  // places it first.
  std::optional<std::array<cv::Point2d, 4>> expected;
  if (r.marker_left) expected = roi::markerInRightView(*r.marker_left, calib, o.desk.marker_size_m);
  r.marker_right = expected ? roi::detectMarkerNear(grey_R, o.desk.marker_id, *expected)
                            : roi::detectMarker(grey_R, o.desk.marker_id);
  if ((r.marker_left && r.marker_right) || !o.stereo_desk.enabled) {
    r.left = roiFor(grey_L, explicit_roi, r.marker_left, o);
    r.right = roiFor(grey_R, explicit_roi, r.marker_right, o);
    r.source = r.marker_left && r.marker_right ? DeskSource::kMarker : DeskSource::kNone;
    return r;
  }
  try {
    r.stereo_desk = known_desk ? *known_desk : roi::deskFromStereo(grey_L, grey_R, calib, o.stereo_desk);
  } catch (const Error& e) {
    if (e.code() != ErrorCode::kNotFound) throw;
    if (!explicit_roi)
      throw Error(ErrorCode::kNotFound,
                  markerMissing(o) + (r.marker_left || r.marker_right ? " in both views" : "") +
                      ", and no desk in the stereo pair (" + e.what() +
                      "): turn the camera towards the desk or give an explicit ROI");
    r.left = roiFor(grey_L, explicit_roi, r.marker_left, o);
    r.right = roiFor(grey_R, explicit_roi, r.marker_right, o);
    return r;
  }
  r.source = DeskSource::kStereo;
  for (const bool left : {true, false}) {
    const cv::Mat& grey = left ? grey_L : grey_R;
    ImageRoi roi = explicit_roi ? roi::explicitRoi(*explicit_roi, grey.size())
                                : roi::stereoDeskRoi(*r.stereo_desk, calib, left, o.roi_margin_px);
    roi.image_from_desk = r.stereo_desk->imageFromPlane(left ? calib.P_L : calib.P_R);
    (left ? r.left : r.right) = inContent(std::move(roi), roi::contentArea(grey, o.frame), grey.size());
  }
  return r;
}

}  // namespace

StereoRois findStereoRois(const cv::Mat& grey_L, const cv::Mat& grey_R,
                          const camera::StereoCalibration& calib,
                          const std::optional<cv::Rect>& explicit_roi, const ChainOptions& o) {
  return stereoRois(grey_L, grey_R, calib, explicit_roi, o, nullptr);
}

namespace {

// An explicit ROI, checked against the delivered image, in working pixels.
cv::Rect workingRoi(const WorkingScale& ws, const cv::Rect& delivered) {
  roi::explicitRoi(delivered, ws.delivered());  // throws when it is not inside the image
  return ws.toWorking(delivered) & cv::Rect(cv::Point(0, 0), ws.working());
}

StereoResult recognizeWorking(const cv::Mat& left, const cv::Mat& right,
                              const camera::StereoCalibration& calib,
                              const std::optional<cv::Rect>& explicit_roi, const ChainOptions& o,
                              const std::optional<roi::MarkerDetection>* known_left,
                              const roi::StereoDesk* known_desk = nullptr);

// The classified outlines of one view in an ROI already found (options checked).
ViewResult recognizeIn(const cv::Mat& image, ImageRoi roi, std::optional<roi::MarkerDetection> marker,
                       const ChainOptions& o) {
  ViewResult v;
  v.roi = std::move(roi);
  v.marker = std::move(marker);
  v.segmentation = segmentation::segment(image, v.roi, o.boundary);
  v.candidates = features::findCandidates(v.segmentation, o.features, &v.candidates_truncated,
                                          nullptr, nullptr, &v.line_support);
  appendPositives(&v, v.candidates, o);
  return v;
}

}  // namespace

WorkingView workingView(const cv::Mat& image, const std::optional<cv::Rect>& explicit_roi,
                        const ChainOptions& o) {
  o.check();
  if (image.empty()) throw Error(ErrorCode::kBadImage, "empty image");
  const ChosenScale c = chooseScale(image, o);
  WorkingView w{c.scale, {}, {}, {}};
  w.image = w.scale.image(image);
  std::optional<cv::Rect> roi = explicit_roi;
  if (roi) roi = workingRoi(w.scale, *roi);
  const cv::Mat grey = segmentation::toGrey(w.image);
  w.marker = c.known() ? *c.known() : roi::detectMarker(grey, o.desk.marker_id);
  w.roi = roiFor(grey, roi, w.marker, o);
  return w;
}

WorkingView stereoWorkingView(const cv::Mat& left, const cv::Mat& right,
                              const camera::StereoCalibration& calib,
                              const std::optional<cv::Rect>& explicit_roi, const ChainOptions& o) {
  checkStereoInput(left, right, calib, o);
  const ChosenScale c = chooseScale(left, o);
  WorkingView w{c.scale, {}, {}, {}};
  w.image = w.scale.image(left);
  std::optional<cv::Rect> roi = explicit_roi;
  if (roi) roi = workingRoi(w.scale, *roi);
  StereoRois r = stereoRois(segmentation::toGrey(w.image), segmentation::toGrey(w.scale.image(right)),
                            w.scale.toWorking(calib), roi, o, c.known());
  w.roi = std::move(r.left);
  w.marker = std::move(r.marker_left);
  return w;
}

ViewResult recognizeView(const cv::Mat& image, const std::optional<cv::Rect>& explicit_roi,
                         const ChainOptions& o) {
  const WorkingView w = workingView(image, explicit_roi, o);
  ViewResult v = recognizeIn(w.image, w.roi, w.marker, o);
  v.books = viewBooks(v, o, w.image.size());
  w.scale.toDelivered(&v);
  return v;
}

StereoResult recognizeStereo(const cv::Mat& left, const cv::Mat& right,
                             const camera::StereoCalibration& calib,
                             const std::optional<cv::Rect>& explicit_roi, const ChainOptions& o) {
  checkStereoInput(left, right, calib, o);
  const ChosenScale c = chooseScale(left, o);
  const WorkingScale& ws = c.scale;
  StereoResult res = recognizeWorking(ws.image(left), ws.image(right), ws.toWorking(calib),
                                      explicit_roi ? std::optional<cv::Rect>(workingRoi(ws, *explicit_roi))
                                                   : std::nullopt,
                                      o, c.known());
  ws.toDelivered(&res);
  res.working_width_px = c.width;
  // No marker to choose the scale by, but a desk measured in stereo: the same rule on a
  // marker-sized square at the desk's centre (the desk's centre lies a little farther than the
  // marker: 770-786 against 807 px/m on the simulated rig, inside the dead band), and the chain
  // run again at that width when it differs, on the desk already measured.
  if (c.looked && !c.marker && res.stereo_desk && !explicit_roi) {
    const roi::StereoDesk& d = *res.stereo_desk;
    const double h = 0.5 * o.desk.marker_size_m;
    std::vector<cv::Point2d> ideal;
    for (const cv::Point2d uv : {cv::Point2d(-h, -h), cv::Point2d(h, -h), cv::Point2d(h, h), cv::Point2d(-h, h)})
      ideal.push_back(camera::StereoCalibration::project(calib.P_L, d.toWorld(uv)));
    const std::vector<cv::Point2d> px = calib.distortLeft(ideal);
    const int width = widthForSquare(left, {px[0], px[1], px[2], px[3]}, o.desk.marker_size_m, o);
    if (width != c.width) {
      const WorkingScale other(left.size(), width);
      StereoResult again = recognizeWorking(other.image(left), other.image(right), other.toWorking(calib),
                                            std::nullopt, o, nullptr, &d);
      other.toDelivered(&again);
      again.working_width_px = width;
      return again;
    }
  }
  return res;
}

void appendPositives(ViewResult* v, const std::vector<features::Candidate>& candidates,
                     const ChainOptions& o) {
  const double roi_area = v->roi.area();
  std::vector<cv::Point2d> centroids;  // cornerMean of each positive, a prefilter (quad.h)
  for (const auto& p : v->positives) centroids.push_back(cornerMean(p.candidate.corners));
  for (const auto& c : candidates) {
    Book2D b;
    b.candidate = c;
    b.features = classify::computeFeatures(c, roi_area);
    b.decision = classify::classify(b.features, o.classifier);
    if (!b.decision.is_book) continue;
    // The marker is in view, so nothing lies on it: an outline round it is no book's top (the
    // desk's own border is one, inside the ROI that is grown past it).
    if (v->marker && quadInside(Quad{v->marker->corners[0], v->marker->corners[1],
                                     v->marker->corners[2], v->marker->corners[3]},
                                c.corners))
      continue;
    // Near-identical outlines from neighbouring Hough lines: keep the first (best supported).
    const cv::Point2d m = cornerMean(c.corners);
    bool dup = false;
    for (size_t k = 0; k < v->positives.size() && !dup; ++k)
      dup = cv::norm(centroids[k] - m) < 3.0 &&
            maxCornerDistance(v->positives[k].candidate.corners, c.corners) < 3.0;
    if (dup) continue;
    b.corners = c.corners;  // intersections of sub-pixel lines
    v->positives.push_back(b);
    centroids.push_back(m);
  }
}

namespace {

StereoResult recognizeWorking(const cv::Mat& left, const cv::Mat& right,
                              const camera::StereoCalibration& calib,
                              const std::optional<cv::Rect>& explicit_roi, const ChainOptions& o,
                              const std::optional<roi::MarkerDetection>* known_left,
                              const roi::StereoDesk* known_desk) {
  StereoResult res;
  const cv::Mat grey_L = segmentation::toGrey(left), grey_R = segmentation::toGrey(right);
  StereoRois rois = stereoRois(grey_L, grey_R, calib, explicit_roi, o, known_left, known_desk);
  res.left = recognizeIn(left, std::move(rois.left), std::move(rois.marker_left), o);
  res.right = recognizeIn(right, std::move(rois.right), std::move(rois.marker_right), o);
  res.desk_source = rois.source;
  res.stereo_desk = std::move(rois.stereo_desk);
  if (res.stereo_desk)
    res.desk_plane = stereo::Plane{res.stereo_desk->n, res.stereo_desk->d};
  else
    res.desk_plane = markerDeskPlane(res.left, res.right, calib, grey_L, grey_R, o);

  std::vector<StereoMatch> matches =
      matchOutlines(res.left, res.right, grey_L, grey_R, calib, res.desk_plane, o, res.desk_source);
  std::vector<StereoMatch> kept_matches;
  std::optional<stereo::HeightMap> heights;
  // An outline that the dense heights drop because the desk shows inside it (two books' borders
  // joined across the desk) may have displaced the books' own outlines in the selection: choose
  // again without it (at most twice; rare, so the cost is that of the few pairs concerned).
  // What the rounds add to res (addOccludedBooks appends outlines to both views, dropCoverParts
  // the dropped parts): cut back to these sizes before another round.
  const size_t n_cand_L = res.left.candidates.size(), n_cand_R = res.right.candidates.size();
  const size_t n_pos_L = res.left.positives.size(), n_pos_R = res.right.positives.size();
  const size_t n_dropped = res.dropped_parts_left.size();
  CoverHeights first_heights;  // the first round's dense heights, for the later rounds
  for (int round = 0;; ++round) {
    kept_matches.clear();
    heights.reset();  // only this round's dense heights go on to the stack test
    for (int k : selectBooks(matches, res.left, res.right, calib, res.desk_plane, o, grey_L, grey_R))
      kept_matches.push_back(matches[k]);
    kept_matches = mergeCoverParts(std::move(kept_matches), res.left, grey_L, grey_R, calib, o);
    addOccludedBooks(&res, &kept_matches, grey_L, grey_R, calib, o);
    std::vector<Quad> seen_through;
    dropCoverParts(&kept_matches, &res, grey_L, grey_R, calib, o, matches, &heights, &seen_through,
                   &first_heights);
    if (seen_through.empty() || round == 2) break;
    const size_t n_before = matches.size();
    matches.erase(std::remove_if(matches.begin(), matches.end(),
                                 [&](const StereoMatch& m) {
                                   for (const Quad& q : seen_through)
                                     if (maxCornerDistance(m.leftCorners(res.left), q) < 0.5) return true;
                                   return false;
                                 }),
                  matches.end());
    if (matches.size() == n_before) break;
    res.left.candidates.resize(n_cand_L);
    res.right.candidates.resize(n_cand_R);
    res.left.positives.resize(n_pos_L);
    res.right.positives.resize(n_pos_R);
    res.dropped_parts_left.resize(n_dropped);
  }
  if (o.fit_sides) fitBookSides(&kept_matches, res, calib, o);
  if (o.cover_plane.enabled) refineDepths(&kept_matches, res, grey_L, grey_R, calib, o);
  if (res.desk_plane)
    dropImpossibleStacks(&kept_matches, *res.desk_plane, heights ? &*heights : nullptr, calib,
                         o.same_plane_m, o.max_covered);
  const auto& PL = res.left.positives;
  int id = 0;
  for (const StereoMatch& km : kept_matches) {
    const StereoMatch* m = &km;
    Book3D b;
    b.id = id++;
    b.corners_left = m->leftCorners(res.left);
    b.corners_right = m->image_right;
    b.corners_world = m->book.corners_world;
    b.frame = m->book.frame;
    b.confidence = PL[m->left].decision.confidence;
    b.epipolar_px = m->book.epipolar_px;
    b.reprojection_px = m->book.reprojection_px;
    b.ncc = m->book.ncc;
    b.height_above_desk_m = m->height;
    res.books.push_back(b);
  }
  if (res.desk_plane) markBooksUnderOthers(&res.books, *res.desk_plane, o.same_plane_m);
  return res;
}

}  // namespace

}  // namespace rovis::pipeline
