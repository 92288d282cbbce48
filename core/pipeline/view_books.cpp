#include "pipeline/view_books.h"

#include <algorithm>
#include <numeric>

#include "pipeline/book_selection.h"

namespace rovis::pipeline {

bool hasSideFace(const Quad& top, const std::vector<features::Candidate>& candidates,
                 double min_px, double max_px) {
  const cv::Point2d centre = (top[0] + top[1] + top[2] + top[3]) * 0.25;
  for (const auto& c : candidates) {
    const int k = oneSideMovedOut(top, c.corners);
    if (k < 0) continue;
    const cv::Point2d a = top[k], b = top[(k + 1) % 4], d = b - a;
    cv::Point2d out(-d.y, d.x);
    out *= 1.0 / std::max(1e-9, cv::norm(out));
    if (out.dot((a + b) * 0.5 - centre) < 0) out = -out;
    // How far the moved side lies beyond the top's side (its farther end).
    double beyond = 0;
    for (const auto& p : c.corners) beyond = std::max(beyond, (p - a).dot(out));
    if (beyond >= min_px && beyond <= max_px) return true;
  }
  return false;
}

std::vector<Book2D> viewBooks(const ViewResult& v, const ChainOptions& o) {
  const auto& P = v.positives;
  std::vector<int> order(P.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return P[a].candidate.evidence() > P[b].candidate.evidence();
  });
  std::vector<Book2D> books;
  auto overlapsKept = [&](const Quad& q) {
    for (const Book2D& b : books)
      if (smallerOverlap(b.corners, q) > o.max_overlap) return true;
    return false;
  };
  for (int i : order) {
    // "Top + side face" outlines are books only where stereo lifts them to the top.
    if (P[i].candidate.side_face_side >= 0) continue;
    if (overlapsKept(P[i].corners)) continue;
    if (o.view_needs_side_face &&
        !hasSideFace(P[i].corners, v.candidates, o.view_side_face_min_px, o.view_side_face_max_px))
      continue;
    books.push_back(P[i]);
  }
  return books;
}

}  // namespace rovis::pipeline
