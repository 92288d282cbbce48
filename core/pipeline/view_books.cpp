#include "pipeline/view_books.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/error.h"
#include "pipeline/book_selection.h"

namespace rovis::pipeline {

void ViewSideFaceOptions::check() const {
  if (!(min_px >= 0 && max_px > min_px && max_px <= 1000) || !(contrast > 0) ||
      !(support > 0 && support <= 1) || !(max_fraction > 0) || !(min_facing >= -1 && min_facing <= 1) ||
      !(max_run_on >= 0 && max_run_on <= 1))
    throw Error(ErrorCode::kBadArgument, "side face test: 0 <= min < max pixels, a positive "
                                         "contrast and fraction, a support in (0, 1], a "
                                         "facing cosine in [-1, 1] and a run-on in [0, 1] needed");
}

bool hasSideFace(const Quad& top, const segmentation::Segmentation& seg,
                 const ViewSideFaceOptions& o, const roi::ImageDown& down) {
  const cv::Rect& roi = seg.roi.rect;
  // Gradient across unit direction n at full-image point q (nearest pixel); -1 outside the ROI.
  auto across = [&](const cv::Point2d& q, const cv::Point2d& n) {
    const int x = cvRound(q.x) - roi.x, y = cvRound(q.y) - roi.y;
    if (x < 0 || y < 0 || x >= seg.dx.cols || y >= seg.dx.rows) return -1.0;
    return std::abs(seg.dx.at<short>(y, x) * n.x + seg.dy.at<short>(y, x) * n.y);
  };
  const int first = static_cast<int>(std::ceil(o.min_px)), last = static_cast<int>(std::floor(o.max_px));
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a = top[k], b = top[(k + 1) % 4];
    const double len = cv::norm(b - a);
    if (len < 10) continue;
    // A face no higher than a fraction of the top's extent across this side: a book is far
    // thinner than it is wide (a parallel border far beyond a sheet is the desk's own).
    const int until = std::min(last, static_cast<int>(o.max_fraction * extentAcross(top, k)));
    if (until < first) continue;
    const cv::Point2d d = (b - a) / len;
    const cv::Point2d n = outwardNormal(top, k);
    // A face turned away from the camera is not seen: what lies beyond such a side is the desk
    // (its grain, a shadow, a neighbour's border).
    if (o.min_facing > -1 && n.dot(down.at(0.5 * (a + b))) < o.min_facing) continue;
    // Each sample's profile across the side, one value per pixel outwards from 2 px inside it:
    // profile[i] at offset i - 2, as far as the ridge test reads; every 2 px from t0 to t1 of
    // the side's length (beyond its ends for t0 < 0 or t1 > 1).
    auto profilesAlong = [&](double t0, double t1) {
      std::vector<std::vector<double>> out;
      for (double t = t0 * len; t <= t1 * len; t += 2.0) {
        std::vector<double> g(static_cast<size_t>(until + 5));
        for (size_t i = 0; i < g.size(); ++i) g[i] = across(a + d * t + n * (static_cast<double>(i) - 2), n);
        out.push_back(std::move(g));
      }
      return out;
    };
    const std::vector<std::vector<double>> profiles = profilesAlong(0.15, 0.85);
    std::vector<double> own;  // the side's contrast: the largest within 1 px of it
    for (const auto& g : profiles)
      if (const double m = std::max({g[1], g[2], g[3]}); m >= 0) own.push_back(m);
    if (own.size() < 5) continue;
    std::nth_element(own.begin(), own.begin() + static_cast<long>(own.size() / 2), own.end());
    const double floor_g = o.contrast * own[own.size() / 2];
    if (!(floor_g > 0)) continue;
    // The fraction of the profiles (inside the ROI) with a ridge of their own, at least
    // floor_g, within 1 px of the offset: a local maximum along the normal; 0 for fewer than 3.
    auto backedFraction = [&](const std::vector<std::vector<double>>& ps, int off) {
      int backed = 0, seen = 0;
      for (const auto& g : ps) {
        if (g[static_cast<size_t>(off + 2)] < 0) continue;
        ++seen;
        bool ridge = false;
        for (int i = off + 1; i <= off + 3 && !ridge; ++i)
          ridge = g[i] >= floor_g && g[i] >= g[i - 1] && g[i] >= g[i + 1] && g[i] > g[i - 2];
        backed += ridge;
      }
      return seen >= 3 ? static_cast<double>(backed) / seen : 0.0;
    };
    // A face's bottom edge ends with the side (beyond a corner the face below the next side
    // turns away): the same edge running on past either end, 5-30 % of the side's length further
    // (the profiles there), is longer than the book, the desk's grain or border or another
    // object's edge.
    // Sampled only once an offset passes the test.
    std::vector<std::vector<double>> before, after;
    for (int off = first; off <= until; ++off) {
      if (backedFraction(profiles, off) < o.support) continue;
      if (o.max_run_on < 1) {
        if (before.empty()) before = profilesAlong(-0.3, -0.05), after = profilesAlong(1.05, 1.3);
        if (backedFraction(before, off) > o.max_run_on || backedFraction(after, off) > o.max_run_on)
          continue;
      }
      return true;
    }
  }
  return false;
}

void nestedTiesLargerFirst(const std::vector<Book2D>& P, double fraction, std::vector<int>* order,
                           const roi::ImageDown& down) {
  if (!(fraction > 0)) return;
  auto rank = [&](int i) { return P[static_cast<size_t>(i)].candidate.evidence(); };
  // b is a with a side moved out, that side not one facing "down" (towards the camera).
  auto nests = [&](int a, int b) {
    const Quad& qa = P[static_cast<size_t>(a)].corners;
    const Quad& qb = P[static_cast<size_t>(b)].corners;
    if (!(area(qa) > 0.8 * area(qb))) return false;
    const int side = oneSideMovedOut(qa, qb);
    if (side < 0) return false;
    const cv::Point2d mid = 0.5 * (qa[side] + qa[(side + 1) % 4]);
    return outwardNormal(qa, side).dot(down.at(mid)) <= 0.3;
  };
  promoteNestedTies(order, rank, fraction, nests);
}

std::vector<Book2D> viewBooks(const ViewResult& v, const ChainOptions& o, const cv::Size& image) {
  const auto& P = v.positives;
  roi::ImageDown down;
  if (v.roi.image_from_desk) {
    const cv::Rect& r = v.roi.rect;
    if (auto d = roi::ImageDown::fromDeskHomography(*v.roi.image_from_desk, image,
                                                    {r.x + 0.5 * r.width, r.y + 0.5 * r.height}))
      down = *d;
  }
  std::vector<int> order(P.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return P[a].candidate.evidence() > P[b].candidate.evidence();
  });
  nestedTiesLargerFirst(P, o.nested_tie_fraction, &order, down);
  std::vector<Book2D> books;
  for (int i : order) {
    // "Top + side face" outlines are books only where stereo lifts them to the top.
    if (P[i].candidate.side_face_side >= 0) continue;
    bool overlaps = false;
    for (const Book2D& b : books) overlaps = overlaps || smallerOverlap(b.corners, P[i].corners) > o.max_overlap;
    if (overlaps) continue;
    if (o.view_side_face.enabled && !hasSideFace(P[i].corners, v.segmentation, o.view_side_face, down))
      continue;
    books.push_back(P[i]);
  }
  return books;
}

}  // namespace rovis::pipeline
