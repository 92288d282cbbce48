#include "pipeline/book_selection.h"

#include "pipeline/side_faces.h"

#include <algorithm>
#include <numeric>

#include <opencv2/imgproc.hpp>

namespace rovis::pipeline {
namespace {

std::vector<cv::Point2d> toVec(const Quad& q) { return {q.begin(), q.end()}; }
Quad toQuad(const std::vector<cv::Point2d>& v) { return {v[0], v[1], v[2], v[3]}; }

double smallerOverlap(const Quad& a, const Quad& b) {
  return area(a) < area(b) ? overlapFraction(a, b) : overlapFraction(b, a);
}

}  // namespace

std::vector<StereoMatch> matchOutlines(const ViewResult& lv, const ViewResult& rv,
                                       const cv::Mat& grey_L, const cv::Mat& grey_R,
                                       const camera::StereoCalibration& calib,
                                       const std::optional<stereo::Plane>& desk,
                                       const ChainOptions& o) {
  const cv::Matx33d F = calib.fundamental();
  const auto& PL = lv.positives;
  const auto& PR = rv.positives;
  std::vector<stereo::EpipolarQuad> ER(PR.size());
  std::vector<double> area_R(PR.size());
  for (size_t j = 0; j < PR.size(); ++j) {
    ER[j] = stereo::EpipolarQuad::right(F, toQuad(calib.undistortRight(toVec(PR[j].corners))));
    area_R[j] = area(ER[j].corners);
  }

  std::vector<bool> inside(PL.size(), false);
  for (size_t i = 0; i < PL.size(); ++i)
    for (size_t j = 0; j < PL.size() && !inside[i]; ++j)
      if (i != j && PL[j].candidate.area_px > 1.02 * PL[i].candidate.area_px &&
          overlapFraction(PL[i].corners, PL[j].corners) > 0.95)
        inside[i] = true;

  std::vector<StereoMatch> out;
  for (size_t i = 0; i < PL.size(); ++i) {
    const stereo::EpipolarQuad EL = stereo::EpipolarQuad::left(F, toQuad(calib.undistortLeft(toVec(PL[i].corners))));
    const Quad& il = EL.corners;
    const double area_L = area(il);
    StereoMatch best;
    for (size_t j = 0; j < PR.size(); ++j) {
      // The same outline seen from two points a baseline apart keeps roughly its image area.
      if (area_R[j] < 0.5 * area_L || area_R[j] > 2.0 * area_L) continue;
      int s = 0;
      if (stereo::bestShift(EL, ER[j], &s) > o.stereo.max_epipolar_px) continue;
      Quad ir, dr;
      for (int k = 0; k < 4; ++k) ir[k] = ER[j].corners[(k + s) % 4], dr[k] = PR[j].corners[(k + s) % 4];
      auto book = stereo::reconstructBook(calib, F, il, ir, grey_L, grey_R, PL[i].corners, dr, o.stereo);
      if (!book) continue;
      const double score = book->ncc - 0.05 * book->epipolar_px;
      if (best.left >= 0 && score <= best.score) continue;
      best.left = static_cast<int>(i);
      best.right = static_cast<int>(j);
      best.book = *book;
      best.book.right_shift = s;
      best.image_right = dr;
      best.score = score;
    }
    if (best.left < 0) continue;
    if (desk) {
      double lowest = 1e9, highest = -1e9, mean = 0;
      for (const auto& X : best.book.corners_world) {
        const double h = desk->signedDistance(X);
        lowest = std::min(lowest, h);
        highest = std::max(highest, h);
        mean += h / 4;
      }
      if (lowest < o.min_height_above_desk_m || highest > o.max_height_above_desk_m) continue;
      // Books lie flat on the desk (paper Section III.D), and so do books lying on books.
      const cv::Matx33d& R = best.book.frame.R;
      const double cos_tilt = std::abs(R(0, 2) * desk->n[0] + R(1, 2) * desk->n[1] + R(2, 2) * desk->n[2]);
      if (cos_tilt < std::cos(o.max_tilt_deg * CV_PI / 180.0)) continue;
      best.height = mean;
      // Only outermost outlines can be "top + side face": one inside another positive is part of
      // a cover (its sides on printed lines), and lifting it would invent a book.
      if (auto lifted = inside[i] ? std::nullopt : liftSideFaces(best.book.corners_world, best.book.left, best.book.right, lv, calib, *desk)) {
        auto deliver = [](const std::vector<cv::Point2d>& v) { return Quad{v[0], v[1], v[2], v[3]}; };
        const Quad dl = deliver(calib.distortLeft(toVec(lifted->ideal_left)));
        const Quad dr = deliver(calib.distortRight(toVec(lifted->ideal_right)));
        if (auto book = stereo::reconstructBook(calib, F, lifted->ideal_left, lifted->ideal_right, grey_L, grey_R, dl, dr, o.stereo)) {
          book->right_shift = best.book.right_shift;
          best.book = *book;
          best.image_right = dr;
          best.lifted_left = dl;
        }
      }
      best.side_evidence = sideFaceEvidence(best.book.corners_world, lv, calib, *desk);
    }
    out.push_back(best);
  }
  return out;
}

std::vector<int> selectBooks(const std::vector<StereoMatch>& m, const ViewResult& lv,
                             const camera::StereoCalibration& calib,
                             const std::optional<stereo::Plane>& desk, const ChainOptions& o) {
  const auto& PL = lv.positives;
  const size_t n = m.size();
  std::vector<bool> dropped(n, false);
  // An outline that the box of another outline's top face explains as "top + side face(s)" is
  // replaced by that top face when that box's side faces are clearly better seen than those
  // the outline's own box predicts (see side_faces.h).
  if (desk)
    for (size_t a = 0; a < n; ++a) {
      const auto outlines = sideFaceOutlines(m[a].book.corners_world, m[a].leftCorners(lv), calib, *desk);
      for (size_t b = 0; b < n; ++b) {
        if (a == b || dropped[b]) continue;
        for (const Quad& q : outlines)
          if (maxCornerDistance(PL[m[b].left].corners, q) < o.side_face_match_px &&
              m[a].side_evidence >= m[b].side_evidence + o.side_face_margin)
            dropped[b] = true;
      }
    }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Most edge evidence first (Candidate::evidence): a cover wins over its inner frames and over
  // the parts a spine band cuts it into (same support, longer sides), a book over the outline
  // that runs on along its sides to the desk edge (the gaps count against it), a top face whose
  // side faces are where the box model puts them over one whose are not.
  auto rank = [&](int i) { return lv.positives[m[i].left].candidate.evidence() * m[i].side_evidence; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rank(a) > rank(b); });
  std::vector<int> kept;
  for (int i : order) {
    if (dropped[i]) continue;
    bool keep = true;
    for (int k : kept) {
      if (m[k].right == m[i].right) {
        keep = false;
        break;
      }
      const double ov = smallerOverlap(m[k].leftCorners(lv), m[i].leftCorners(lv));
      if (ov <= o.max_overlap) continue;
      // One surface: m[i]'s origin lies in m[k]'s plane.
      const cv::Matx33d& R = m[k].book.frame.R;
      const cv::Vec3d nk(R(0, 2), R(1, 2), R(2, 2));
      const double gap = std::abs(nk.dot(m[i].book.frame.origin - m[k].book.frame.origin));
      if (gap < o.same_plane_m || ov > 0.9) {
        keep = false;
        break;
      }
    }
    if (keep) kept.push_back(i);
  }
  return kept;
}

}  // namespace rovis::pipeline
