#include "pipeline/occluded_books.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace rovis::pipeline {

std::vector<cv::Point2d> boxPoints(const StereoMatch& m, const ViewResult& view_left,
                                   const camera::StereoCalibration& calib, const stereo::Plane& desk,
                                   bool left, double max_drop_m) {
  std::vector<cv::Point2d> ideal;
  for (const cv::Vec3d& X : m.book.corners_world) {
    // A book on the desk shows its side faces down to the desk; one lying on another only
    // down to that one, which is not known here.
    const double h = std::min(desk.signedDistance(X), max_drop_m);
    for (const cv::Vec3d& P : {X, cv::Vec3d(X - h * desk.n)})
      ideal.push_back(camera::StereoCalibration::project(left ? calib.P_L : calib.P_R, P));
  }
  std::vector<cv::Point2d> px = left ? calib.distortLeft(ideal) : calib.distortRight(ideal);
  // The reported outline too: a lifted or merged top differs from the triangulated corners
  // only by sub-pixels, but a book without stereo corners would otherwise leave no mark.
  const Quad& q = left ? m.leftCorners(view_left) : m.image_right;
  px.insert(px.end(), q.begin(), q.end());
  px.erase(std::remove_if(px.begin(), px.end(),
                          [](const cv::Point2d& p) { return !std::isfinite(p.x) || !std::isfinite(p.y); }),
           px.end());
  return px;
}

features::Occluders occluders(const std::vector<StereoMatch>& books, const ViewResult& view_left,
                              const camera::StereoCalibration& calib, const stereo::Plane& desk,
                              const ImageRoi& roi, bool left, int grow_px, double max_drop_m) {
  features::Occluders occ;
  occ.labels = cv::Mat::zeros(roi.rect.size(), CV_8U);
  const cv::Mat element = cv::getStructuringElement(
      cv::MORPH_RECT, {2 * std::max(0, grow_px) + 1, 2 * std::max(0, grow_px) + 1});
  for (size_t j = 0; j < books.size() && j < 8; ++j) {
    const StereoMatch& m = books[j];
    occ.outlines.push_back(left ? m.leftCorners(view_left) : m.image_right);
    std::vector<cv::Point> pts;
    for (const auto& p : boxPoints(m, view_left, calib, desk, left, max_drop_m))
      pts.emplace_back(cvRound(p.x) - roi.rect.x, cvRound(p.y) - roi.rect.y);
    if (pts.size() < 3) continue;
    std::vector<cv::Point> hull;
    cv::convexHull(pts, hull);
    cv::Mat one = cv::Mat::zeros(occ.labels.size(), CV_8U);
    cv::fillConvexPoly(one, hull, 255);
    cv::dilate(one, one, element);
    cv::Mat bit;
    cv::bitwise_and(one, cv::Scalar(1u << j), bit);
    cv::bitwise_or(occ.labels, bit, occ.labels);
  }
  return occ;
}

void addOccludedBooks(StereoResult* res, std::vector<StereoMatch>* kept, const cv::Mat& grey_L,
                      const cv::Mat& grey_R, const camera::StereoCalibration& calib,
                      const ChainOptions& o) {
  if (!o.find_occluded || !res->desk_plane || kept->empty()) return;
  const stereo::Plane& desk = *res->desk_plane;
  // Grown past the occluder's own border, whose edges would otherwise back or break the sides
  // that end at it, and because the box is an estimate (docs/paper-notes.md).
  const int grow = static_cast<int>(std::ceil(o.features.support_tolerance_px)) + 3;
  // The outlines of one view that run under the kept books, classified: a copy of the view
  // with only those as candidates and positives.
  auto search = [&](const ViewResult& view, bool left) {
    const features::Occluders hidden =
        occluders(*kept, res->left, calib, desk, view.roi, left, grow, o.occluder_max_drop_m);
    ViewResult v = view;
    v.candidates = features::findCandidates(view.segmentation, o.features, nullptr, &hidden);
    v.positives.clear();
    appendPositives(&v, v.candidates, o);
    return v;
  };
  // The left view first: most frames have no outline there that runs under a book.
  const ViewResult l2 = search(res->left, true);
  if (l2.positives.empty()) return;
  const ViewResult r2 = search(res->right, false);
  if (r2.positives.empty()) return;

  const std::vector<StereoMatch> matches = matchOutlines(l2, r2, grey_L, grey_R, calib, desk, o);
  std::vector<StereoMatch> found;
  std::vector<bool> replaced(kept->size(), false);
  for (const int k : selectBooks(matches, l2, r2, calib, desk, o)) {
    const StereoMatch& m = matches[k];
    if (!m.height) continue;
    const Quad& q = m.leftCorners(l2);
    bool occluder = false, ok = true;
    std::vector<size_t> parts;
    for (size_t j = 0; j < kept->size() && ok; ++j) {
      const StereoMatch& b = (*kept)[j];
      const Quad& bq = b.leftCorners(res->left);
      if (smallerOverlap(bq, q) <= 0.0) continue;
      const bool inside = quadInside(bq, q, 4.0);
      if (!b.height) {
        ok = false;
      } else if (!inside) {
        // What hides a book lies on it across its border.
        occluder = *b.height > *m.height + o.same_plane_m;
        ok = occluder;
      } else {
        // A seen part of this cover (an outline that stops at a printed band), clearly smaller
        // than the cover: the book with its side faces is not a part of anything.
        ok = std::abs(*b.height - *m.height) < o.same_plane_m &&
             area(bq) < o.max_part_area * area(q);
        if (ok) parts.push_back(j);
      }
    }
    for (const StereoMatch& f : found)
      ok = ok && smallerOverlap(f.leftCorners(l2), q) <= o.max_overlap;
    if (!ok || !occluder) continue;
    for (const size_t j : parts) replaced[j] = true;
    found.push_back(m);
  }
  if (found.empty()) return;
  // The new outlines join the views' lists; the matches index them there.
  const int offset_L = static_cast<int>(res->left.positives.size());
  const int offset_R = static_cast<int>(res->right.positives.size());
  res->left.candidates.insert(res->left.candidates.end(), l2.candidates.begin(),
                              l2.candidates.end());
  res->right.candidates.insert(res->right.candidates.end(), r2.candidates.begin(),
                               r2.candidates.end());
  res->left.positives.insert(res->left.positives.end(), l2.positives.begin(), l2.positives.end());
  res->right.positives.insert(res->right.positives.end(), r2.positives.begin(), r2.positives.end());
  std::vector<StereoMatch> out;
  for (size_t j = 0; j < kept->size(); ++j)
    if (!replaced[j]) out.push_back((*kept)[j]);
  for (StereoMatch m : found) {
    m.left += offset_L;
    m.right += offset_R;
    out.push_back(m);
  }
  *kept = std::move(out);
}

void markBooksUnderOthers(std::vector<Book3D>* books, const stereo::Plane& desk,
                          double same_plane_m, double min_overlap) {
  // Footprints are compared in a basis of the desk plane, heights along its normal.
  const cv::Vec3d n = desk.n / cv::norm(desk.n);
  const cv::Vec3d u =
      cv::normalize(n.cross(std::abs(n[0]) < 0.9 ? cv::Vec3d(1, 0, 0) : cv::Vec3d(0, 1, 0)));
  const cv::Vec3d v = n.cross(u);
  std::vector<Quad> footprint(books->size());
  std::vector<double> height(books->size(), 0.0);
  for (size_t i = 0; i < books->size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      const cv::Vec3d& X = (*books)[i].corners_world[k];
      footprint[i][k] = cv::Point2d(u.dot(X), v.dot(X));
    }
    height[i] = stereo::meanHeight(desk, (*books)[i].corners_world);
  }
  for (size_t low = 0; low < books->size(); ++low) {
    bool under = false;
    for (size_t high = 0; high < books->size() && !under; ++high)
      under = high != low && height[high] > height[low] + same_plane_m &&
              smallerOverlap(footprint[high], footprint[low]) > min_overlap;
    (*books)[low].under_another = under;
  }
}

}  // namespace rovis::pipeline
