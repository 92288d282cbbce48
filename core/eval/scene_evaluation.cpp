#include "eval/scene_evaluation.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace rovis::eval {

namespace {

bool mustBeFound(const sim::BookTruth& t, const MatchOptions& o) {
  return std::max(t.occluded_left, t.occluded_right) < o.max_occlusion &&
         std::min(t.in_image_left, t.in_image_right) >= o.min_in_image;
}

}  // namespace

SceneScore scoreScene(const sim::SceneTruth& truth, const std::vector<pipeline::Book3D>& books,
                      const MatchOptions& o) {
  SceneScore s;
  s.detections = static_cast<int>(books.size());
  std::vector<bool> truth_used(truth.books.size(), false);
  for (const auto& t : truth.books)
    if (mustBeFound(t, o)) ++s.required;
  for (size_t d = 0; d < books.size(); ++d) {
    int best = -1, best_shift = 0;
    double best_px = o.max_corner_px;
    for (size_t i = 0; i < truth.books.size(); ++i) {
      if (truth_used[i]) continue;
      int shift = 0;
      const double px = maxCornerDistance(books[d].corners_left, truth.books[i].corners_left, &shift);
      if (px <= best_px) best_px = px, best = static_cast<int>(i), best_shift = shift;
    }
    if (best < 0) {
      ++s.false_detections;
      continue;
    }
    truth_used[best] = true;
    const auto& t = truth.books[best];
    if (mustBeFound(t, o)) ++s.found;
    BookError e;
    e.truth_id = t.id;
    e.detection = static_cast<int>(d);
    e.corner_px = best_px;
    e.position_error = books[d].frame.origin - t.centre;
    e.position_error_m = cv::norm(e.position_error);
    // Truth corners in the detection's order, so both yaws use the same corner labelling.
    Corners3 aligned;
    for (int k = 0; k < 4; ++k) aligned[k] = t.corners_world[(k + best_shift) % 4];
    e.psi_error_deg = angleDifferenceDeg(books[d].frame.psi_deg, objectFrame(aligned).psi_deg, 180.0);
    s.errors.push_back(e);
  }
  return s;
}

SceneScore scoreView(const sim::SceneTruth& truth, const std::vector<pipeline::Book2D>& books,
                     const MatchOptions& o) {
  SceneScore s = scoreScene(truth, withoutPose(books), o);
  s.errors.clear();  // 3D errors of books without a pose mean nothing
  return s;
}

std::vector<pipeline::Book3D> withoutPose(const std::vector<pipeline::Book2D>& books) {
  std::vector<pipeline::Book3D> as3d(books.size());
  for (size_t i = 0; i < books.size(); ++i) as3d[i].corners_left = books[i].corners;
  return as3d;
}

const char* falseKindName(FalseKind k) {
  switch (k) {
    case FalseKind::kDuplicate: return "second detection of a found book";
    case FalseKind::kOffBorder: return "a book's outline with a side off";
    case FalseKind::kInsideBook: return "inside a book (cover part, printed frame)";
    case FalseKind::kAroundBook: return "around a book (side face, neighbour)";
    case FalseKind::kPartlyBook: return "partly on a book";
    case FalseKind::kNoBook: return "on no book (clutter, desk)";
  }
  return "?";
}

std::vector<FalseDiagnosis> diagnoseFalseDetections(const sim::SceneTruth& truth,
                                                    const std::vector<pipeline::Book3D>& books,
                                                    const MatchOptions& o) {
  // The detections scoreScene() counts as false: those it matched to no book.
  std::vector<bool> matched(books.size(), false);
  for (const BookError& e : scoreScene(truth, books, o).errors) matched[static_cast<size_t>(e.detection)] = true;
  std::vector<FalseDiagnosis> out;
  const auto poly = [](const Quad& q) { return std::vector<cv::Point2f>(q.begin(), q.end()); };
  for (size_t d = 0; d < books.size(); ++d) {
    if (matched[d]) continue;
    double nearest_px = 1e300;
    for (const auto& t : truth.books)
      nearest_px = std::min(nearest_px, maxCornerDistance(books[d].corners_left, t.corners_left));
    FalseDiagnosis f;
    f.detection = static_cast<int>(d);
    const auto det = poly(books[d].corners_left);
    const double det_area = std::abs(cv::contourArea(det));
    double best_inter = 0;
    for (const auto& t : truth.books) {
      const auto tq = poly(t.corners_left);
      std::vector<cv::Point2f> inter;
      const double a = det_area > 0 ? cv::intersectConvexConvex(det, tq, inter) : 0.0;
      if (a <= best_inter) continue;
      best_inter = a;
      f.truth_id = t.id;
      f.on_book = a / det_area;
      f.of_book = a / std::max(1e-9, std::abs(cv::contourArea(tq)));
    }
    if (nearest_px <= o.max_corner_px)
      f.kind = FalseKind::kDuplicate;
    else if (f.on_book >= 0.85 && f.of_book >= 0.85)
      f.kind = FalseKind::kOffBorder;
    else if (f.on_book >= 0.85)
      f.kind = FalseKind::kInsideBook;
    else if (f.of_book >= 0.85)
      f.kind = FalseKind::kAroundBook;
    else if (f.on_book >= 0.3)
      f.kind = FalseKind::kPartlyBook;
    else
      f.kind = FalseKind::kNoBook;
    out.push_back(f);
  }
  return out;
}

const char* lossName(Loss l) {
  switch (l) {
    case Loss::kFound: return "found";
    case Loss::kNoCandidate: return "no candidate outline";
    case Loss::kNotClassified: return "rejected by the classifier";
    case Loss::kNoRightOutline: return "no outline in the right view";
    case Loss::kNotSelected: return "another outline chosen";
  }
  return "?";
}

namespace {

template <typename Items, typename Corners>
double nearestTo(const Items& items, const Quad& q, Corners corners) {
  double best = 1e300;
  for (const auto& it : items) best = std::min(best, maxCornerDistance(corners(it), q));
  return best;
}

// The left view's stages: a candidate, then a positive of the classifier; kNotSelected past them.
Loss leftViewLoss(const sim::BookTruth& t, const pipeline::ViewResult& left, double candidate_px) {
  const auto cand = [](const features::Candidate& c) { return c.corners; };
  const auto pos = [](const pipeline::Book2D& b) { return b.corners; };
  if (nearestTo(left.candidates, t.corners_left, cand) > candidate_px) return Loss::kNoCandidate;
  if (nearestTo(left.positives, t.corners_left, pos) > candidate_px) return Loss::kNotClassified;
  return Loss::kNotSelected;
}

}  // namespace

std::vector<BookDiagnosis> diagnoseScene(const sim::SceneTruth& truth,
                                         const pipeline::StereoResult& res, const MatchOptions& o,
                                         double candidate_px) {
  std::vector<BookDiagnosis> out;
  const auto pos = [](const pipeline::Book2D& b) { return b.corners; };
  const auto book = [](const pipeline::Book3D& b) { return b.corners_left; };
  for (const auto& t : truth.books) {
    if (!mustBeFound(t, o)) continue;
    BookDiagnosis d;
    d.truth_id = t.id;
    if (nearestTo(res.books, t.corners_left, book) <= o.max_corner_px)
      d.loss = Loss::kFound;
    else if ((d.loss = leftViewLoss(t, res.left, candidate_px)) == Loss::kNotSelected &&
             nearestTo(res.right.positives, t.corners_right, pos) > candidate_px)
      d.loss = Loss::kNoRightOutline;
    out.push_back(d);
  }
  return out;
}

std::vector<BookDiagnosis> diagnoseView(const sim::SceneTruth& truth,
                                        const pipeline::ViewResult& left, const MatchOptions& o,
                                        double candidate_px) {
  std::vector<BookDiagnosis> out;
  const auto pos = [](const pipeline::Book2D& b) { return b.corners; };
  for (const auto& t : truth.books) {
    if (!mustBeFound(t, o)) continue;
    BookDiagnosis d;
    d.truth_id = t.id;
    d.loss = nearestTo(left.books, t.corners_left, pos) <= o.max_corner_px
                 ? Loss::kFound
                 : leftViewLoss(t, left, candidate_px);
    out.push_back(d);
  }
  return out;
}

}  // namespace rovis::eval
