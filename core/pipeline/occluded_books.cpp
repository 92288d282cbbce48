#include "pipeline/occluded_books.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pipeline/book_refinement.h"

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

namespace {

// Per chosen book (the first 8), whether a higher one lies against it (their boxes in the left
// view, `boxes` as occluders() marks them, meet) with no lower one beside it: it may be the seen
// part of a book under the higher one, whose far side is that book's border, and whose matched
// right outline can have a side on the side face seen past it (6-7 px out: docs/paper-notes.md,
// twenty-first session). Which it is, the stereo match of the whole outline decides.
std::vector<bool> maybeSeenParts(const std::vector<StereoMatch>& kept,
                                 const features::Occluders& boxes, const ChainOptions& o) {
  const size_t n = std::min<size_t>(kept.size(), 8);
  std::vector<bool> seen_part(n, false);
  std::vector<uint8_t> meets(n, 0);  // bit i of meets[j]: the boxes of i and j meet
  for (int y = 0; y < boxes.labels.rows; ++y) {
    const uchar* row = boxes.labels.ptr<uchar>(y);
    for (int x = 0; x < boxes.labels.cols; ++x)
      if (row[x] & (row[x] - 1))  // two boxes or more
        for (size_t j = 0; j < n; ++j)
          if (row[x] >> j & 1u) meets[j] |= row[x];
  }
  for (size_t j = 0; j < n; ++j) {
    const auto& hj = kept[j].height;
    bool higher = false, lower = false;
    for (size_t i = 0; i < n && hj; ++i) {
      const auto& hi = kept[i].height;
      if (i == j || !(meets[j] >> i & 1u) || !hi) continue;
      higher = higher || *hi > *hj + o.same_plane_m;
      lower = lower || *hi < *hj - o.same_plane_m;
    }
    seen_part[j] = higher && !lower;
  }
  return seen_part;
}

}  // namespace

void addOccludedBooks(StereoResult* res, std::vector<StereoMatch>* kept, const cv::Mat& grey_L,
                      const cv::Mat& grey_R, const camera::StereoCalibration& calib,
                      const ChainOptions& o) {
  if (!o.find_occluded || !res->desk_plane || kept->empty()) return;
  const stereo::Plane& desk = *res->desk_plane;
  // Grown past the occluder's own border, whose edges would otherwise back or break the sides
  // that end at it, and because the box is an estimate (docs/paper-notes.md).
  const int grow = static_cast<int>(std::ceil(o.features.support_tolerance_px)) + 3;
  // The outlines of one view that run under the kept books (`hidden`: what the kept books
  // hide there), classified: a copy of the view with only those as candidates and positives.
  auto search = [&](const ViewResult& view, const features::Occluders& hidden) {
    ViewResult v = view;
    v.candidates =
        features::findCandidates(view.segmentation, o.features, nullptr, &hidden, view.line_support);
    v.positives.clear();
    appendPositives(&v, v.candidates, o);
    return v;
  };
  // The left view first: most frames have no outline there that runs under a book.
  const features::Occluders hidden_L =
      occluders(*kept, res->left, calib, desk, res->left.roi, true, grow, o.occluder_max_drop_m);
  const ViewResult l2 = search(res->left, hidden_L);
  if (l2.positives.empty()) return;
  // How far a chosen outline may lie beyond one running under the chosen books and still be a
  // part of it: kPartTolerancePx, further for a possible seen part of a book under another. In
  // the right view only: the left view's chosen outlines lie on the very lines the search
  // combines, a right one is the partner the stereo match chose, which can differ by a side
  // face.
  const std::vector<bool> seen_part = maybeSeenParts(*kept, hidden_L, o);
  features::Occluders hidden_R =
      occluders(*kept, res->left, calib, desk, res->right.roi, false, grow, o.occluder_max_drop_m);
  hidden_R.part_tolerance_px.assign(seen_part.size(), features::Occluders::kPartTolerancePx);
  for (size_t j = 0; j < seen_part.size(); ++j)
    if (seen_part[j]) hidden_R.part_tolerance_px[j] = o.seen_part_tolerance_px;
  const ViewResult r2 = search(res->right, hidden_R);
  if (r2.positives.empty()) return;

  const std::vector<StereoMatch> matches =
      matchOutlines(l2, r2, grey_L, grey_R, calib, desk, o, res->desk_source, true);
  const cv::Matx33d F = calib.fundamental();
  std::vector<StereoMatch> found;
  std::vector<bool> replaced(kept->size(), false);
  for (const int k : selectBooks(matches, l2, r2, calib, desk, o, grey_L, grey_R)) {
    StereoMatch m = matches[k];
    // Its height is compared with its neighbours': a top tilted by one side on a side face's
    // edge in one view is levelled first where the one-side repair lays it flat.
    levelFlatCover(&m, l2, r2, desk, grey_L, grey_R, calib, F, o);
    if (!m.height) continue;
    const Quad& q = m.leftCorners(l2);
    bool occluder = false, ok = true;
    std::vector<size_t> parts;
    for (size_t j = 0; j < kept->size() && ok; ++j) {
      const StereoMatch& b = (*kept)[j];
      const Quad& bq = b.leftCorners(res->left);
      if (smallerOverlap(bq, q) <= 0.0) continue;
      // (q's left corners may have moved in the one-side repair, so the wider tolerance holds
      // here in the left view too.)
      const bool inside = quadInside(bq, q, hidden_R.partTolerance(j));
      if (!b.height) {
        ok = false;
      } else if (!inside) {
        // What hides a book lies on it across its border.
        occluder = *b.height > *m.height + o.same_plane_m;
        ok = occluder;
      } else {
        // A seen part of this cover (an outline that stops at a printed band), clearly smaller
        // than the cover: the book with its side faces is not a part of anything. A seen part
        // under a higher book (maybeSeenParts) may also lie lower than the cover, its matched
        // right outline on a side face's bottom; lower and inside, it cannot be a book of its
        // own, which the cover would hide.
        ok = (std::abs(*b.height - *m.height) < o.same_plane_m ||
              (j < seen_part.size() && seen_part[j] && *b.height < *m.height)) &&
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
    if (m.right >= 0) m.right += offset_R;
    out.push_back(m);
  }
  *kept = std::move(out);
}

namespace {

// A basis of the desk plane: footprints are compared in it.
struct DeskBasis {
  cv::Vec3d u, v;
  explicit DeskBasis(const stereo::Plane& desk) {
    const cv::Vec3d n = desk.n / cv::norm(desk.n);
    u = cv::normalize(n.cross(std::abs(n[0]) < 0.9 ? cv::Vec3d(1, 0, 0) : cv::Vec3d(0, 1, 0)));
    v = n.cross(u);
  }
  Quad footprint(const std::array<cv::Vec3d, 4>& corners) const {
    Quad q;
    for (int k = 0; k < 4; ++k) q[k] = cv::Point2d(u.dot(corners[k]), v.dot(corners[k]));
    return q;
  }
};

}  // namespace

void dropImpossibleStacks(std::vector<StereoMatch>* kept, const stereo::Plane& desk,
                          const stereo::HeightMap* heights, const camera::StereoCalibration& calib,
                          double same_plane_m, double max_covered) {
  const DeskBasis basis(desk);
  for (;;) {
    const size_t n = kept->size();
    std::vector<Quad> fp(n);
    for (size_t i = 0; i < n; ++i) fp[i] = basis.footprint((*kept)[i].book.corners_world);
    auto higher = [&](size_t a, size_t b) {  // a lies above b
      const auto &ha = (*kept)[a].height, &hb = (*kept)[b].height;
      return a != b && ha && hb && *ha > *hb + same_plane_m;
    };
    std::optional<size_t> drop;
    for (size_t low = 0; low < n && !drop; ++low) {
      // Share of the top under the higher tops, on a 16 x 16 grid of its bilinear
      // parametrisation (the same grid on the top's corners in 3D gives the points), and how
      // much of it each of them covers.
      std::vector<int> by(n, 0);
      std::vector<cv::Vec3d> hidden_points;
      const Quad& q = fp[low];
      const auto& X = (*kept)[low].book.corners_world;
      for (int a = 0; a < 16; ++a)
        for (int b = 0; b < 16; ++b) {
          const double fu = (a + 0.5) / 16, fw = (b + 0.5) / 16;
          const cv::Point2d p = bilinearPoint(q, fu, fw);
          bool hidden = false;
          for (size_t high = 0; high < n; ++high)
            if (higher(high, low) && insideQuad(fp[high], p)) {
              ++by[high];
              hidden = true;
            }
          if (hidden) hidden_points.push_back(bilinearPoint(X, fu, fw));
        }
      if (hidden_points.size() <= max_covered * 256) continue;
      const size_t high = static_cast<size_t>(std::max_element(by.begin(), by.end()) - by.begin());
      drop = low;
      if (!heights) continue;
      // What the left view sees where the higher top would be over the covered part: that top
      // (the lower outline took a part of that book, or of the desk beside it, for a book
      // below), or a surface nearer the lower top's height (the higher outline is no book
      // lying on it: it joined the borders of two books).
      const double h_low = *(*kept)[low].height, h_high = *(*kept)[high].height;
      const cv::Vec3d up = desk.n / cv::norm(desk.n);
      std::vector<cv::Point2d> px;
      for (const cv::Vec3d& P : hidden_points)
        px.push_back(camera::StereoCalibration::project(calib.P_L, P + (h_high - h_low) * up));
      int near_low = 0, near_high = 0;
      for (const float v : heights->heightsAt(calib.distortLeft(px))) {
        if (!std::isfinite(v)) continue;
        (std::abs(v - h_low) < std::abs(v - h_high) ? near_low : near_high)++;
      }
      if (near_low > near_high) drop = high;
    }
    if (!drop) return;
    kept->erase(kept->begin() + static_cast<std::ptrdiff_t>(*drop));
  }
}

void markBooksUnderOthers(std::vector<Book3D>* books, const stereo::Plane& desk,
                          double same_plane_m, double min_overlap) {
  // Footprints are compared in a basis of the desk plane, heights along its normal.
  const DeskBasis basis(desk);
  std::vector<Quad> footprint(books->size());
  std::vector<double> height(books->size(), 0.0);
  for (size_t i = 0; i < books->size(); ++i) {
    footprint[i] = basis.footprint((*books)[i].corners_world);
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
