#include "pipeline/book_refinement.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pipeline/occluded_books.h"
#include "segmentation/line_refinement.h"
#include "stereo/cover_plane.h"

namespace rovis::pipeline {
namespace {

// A quad's sides fitted to the edge pixels along each of them (segmentation/line_refinement.h,
// fitSide), the corners where the fitted sides meet; a side without enough edges stays where it
// is. nullopt when no side moved or a corner would move more than max_move_px.
std::optional<Quad> fitSides(const Quad& q, const segmentation::Segmentation& s,
                             double alignment_tol_deg, double max_move_px) {
  std::array<cv::Vec3d, 4> side;  // homogeneous lines
  bool moved = false;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a = q[k], b = q[(k + 1) % 4];
    if (!(cv::norm(b - a) > 1)) return std::nullopt;
    const auto fitted = segmentation::fitSide(s, alignment_tol_deg, a, b, 0.15, {});
    side[k] = fitted ? cv::Vec3d(fitted->normal().x, fitted->normal().y, -fitted->rho) : lineThrough(a, b);
    moved = moved || fitted.has_value();
  }
  if (!moved) return std::nullopt;
  Quad out;
  for (int k = 0; k < 4; ++k) {
    if (!meetLines(side[(k + 3) % 4], side[k], &out[k])) return std::nullopt;
    if (cv::norm(out[k] - q[k]) > max_move_px) return std::nullopt;
  }
  return out;
}

}  // namespace

void levelFlatCover(StereoMatch* m, const ViewResult& lv, const ViewResult& rv,
                    const stereo::Plane& desk, const cv::Mat& grey_L, const cv::Mat& grey_R,
                    const camera::StereoCalibration& calib, const cv::Matx33d& F,
                    const ChainOptions& o) {
  const double tilt = tiltDeg(m->book, desk);
  if (!(tilt > o.flat_cover_max_tilt_deg)) return;
  const auto rep = repairOneSide(m->book.left, m->book.right, lv, rv, calib, F, desk, o,
                                 o.repair_max_shift_px);
  if (!rep) return;
  auto book = stereo::triangulateBook(calib, F, rep->ideal_left, rep->ideal_right, o.stereo);
  if (!book) return;
  book->frame = objectFrame(book->corners_world);
  // Level after the repair, not only less tilted: a repair of the wrong side lowers the tilt
  // as well (the sweep's pair 27: 9.2 -> 3.4 degrees, and 5 -> 10 mm off).
  if (!(tiltDeg(*book, desk) < std::min(0.5 * tilt, o.flat_cover_max_tilt_deg))) return;
  m->image_right = toQuad(calib.distortRight(toVec(rep->ideal_right)));
  if (rep->view == 0) m->outline_left = toQuad(calib.distortLeft(toVec(rep->ideal_left)));
  book->ncc = stereo::quadNcc(grey_L, m->leftCorners(lv), grey_R, m->image_right, stereo::kCoverGrid);
  m->height = stereo::meanHeight(desk, book->corners_world);
  m->book = *book;
}

void fitBookSides(std::vector<StereoMatch>* matches, const StereoResult& res,
                  const camera::StereoCalibration& calib, const ChainOptions& o) {
  const cv::Matx33d F = calib.fundamental();
  for (StereoMatch& m : *matches) {
    const Quad left = m.leftCorners(res.left);
    const auto l = fitSides(left, res.left.segmentation, o.boundary.alignment_tol_deg, 2.0);
    const auto r = fitSides(m.image_right, res.right.segmentation, o.boundary.alignment_tol_deg, 2.0);
    if (!l && !r) continue;
    const Quad dl = l ? *l : left, dr = r ? *r : m.image_right;
    auto book = stereo::triangulateBook(calib, F, toQuad(calib.undistortLeft(toVec(dl))),
                                        toQuad(calib.undistortRight(toVec(dr))), o.stereo);
    if (!book) continue;
    book->ncc = m.book.ncc;
    book->frame = objectFrame(book->corners_world);
    if (res.desk_plane) {
      if (!liesOnDesk(*book, *res.desk_plane, o)) continue;
      m.height = stereo::meanHeight(*res.desk_plane, book->corners_world);
    }
    m.book = *book;
    m.outline_left = dl;
    m.image_right = dr;
  }
}

void refineDepths(std::vector<StereoMatch>* matches, const StereoResult& res,
                  const cv::Mat& grey_L, const cv::Mat& grey_R,
                  const camera::StereoCalibration& calib, const ChainOptions& o) {
  const cv::Matx33d F = calib.fundamental();
  const std::vector<StereoMatch> selected = *matches;
  std::vector<uint8_t> impossible(selected.size(), 0);
  for (size_t i = 0; i < selected.size(); ++i) {
    const StereoMatch& s = selected[i];
    std::vector<std::vector<cv::Point2d>> hidden;
    for (size_t k = 0; k < selected.size(); ++k) {
      if (k == i) continue;
      const auto& hk = selected[k].height;
      if (hk && s.height && *hk < *s.height + o.same_plane_m) continue;  // not above this one
      std::vector<cv::Point2d> pts = toVec(selected[k].leftCorners(res.left));
      if (hk && s.height && res.desk_plane)
        pts = boxPoints(selected[k], res.left, calib, *res.desk_plane, true, *hk - *s.height);
      if (pts.size() < 3) continue;
      std::vector<cv::Point2f> hull, in(pts.begin(), pts.end());
      cv::convexHull(in, hull);
      hidden.emplace_back(hull.begin(), hull.end());
    }
    const auto plane = stereo::refineCoverPlane(calib, grey_L, grey_R, s.book.left, s.book.right,
                                                o.cover_plane, hidden);
    if (!plane && res.desk_plane)
      levelFlatCover(&(*matches)[i], res.left, res.right, *res.desk_plane, grey_L, grey_R, calib, F, o);
    if (!plane) continue;
    auto book = stereo::triangulateBook(calib, F, s.book.left, plane->ideal_right, o.stereo);
    if (!book) continue;
    StereoMatch& m = (*matches)[i];
    m.image_right = toQuad(calib.distortRight(toVec(plane->ideal_right)));
    book->ncc = stereo::quadNcc(grey_L, s.leftCorners(res.left), grey_R, m.image_right,
                                stereo::kCoverGrid);
    book->frame = objectFrame(book->corners_world);
    if (res.desk_plane) {
      m.height = stereo::meanHeight(*res.desk_plane, book->corners_world);
      // The cover's own plane is no book's top: a print on the desk (a sheet of paper whose
      // outline ran partly along a book's border, so that its corners triangulated higher), or
      // a top tilted more than a book lies (an outline joining the borders of two books).
      if (!liesOnDesk(*book, *res.desk_plane, o)) impossible[i] = 1;
    }
    m.book = *book;
  }
  size_t n = 0;
  for (size_t i = 0; i < matches->size(); ++i)
    if (!impossible[i]) (*matches)[n++] = (*matches)[i];
  matches->resize(n);
}

}  // namespace rovis::pipeline
