// The chosen books against the dense heights of the pair (recognition_chain.cpp, after the
// selection and the search for books under books): cover parts widened to the border or
// dropped, and without a desk plane flat prints dropped.
#include "pipeline/cover_parts.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "pipeline/book_selection.h"
#include "pipeline/level_surfaces.h"
#include "pipeline/side_faces.h"
#include "stereo/height_map.h"

namespace rovis::pipeline {

namespace {

// A chosen outline with one side on a band printed along the cover (a spine band of the spine's
// colour, a border printed like the page edges), while the outline with that side moved out to
// the top's true border lost the selection on edge evidence or found no right partner (the band
// lost its contrast against the spine in the right view): the heights tell, since the band
// between the two sides lies at the chosen outline's level (level_surfaces.h, bandAtLevel, over
// more than max_surface_beyond of it). The widest such band wins, among the matched outlines
// first, else among the left view's book outlines, whose right corners then come from the chosen
// outline's plane, which the band shows they share (the cover's plane refines them later). An
// outer outline that overlaps another chosen book by more than max_overlap is not taken.
// Found / false: demo --scenes 100 262 / 24 -> 265 / 23 (matched outlines) -> 269 / 20 (and
// left ones); seeds 101-200 252 / 36 -> 253 / 35 -> 255 / 33; --noise-seed 1000 257 / 33 ->
// 262 / 29 -> 263 / 28; 40 scenes at 60 lx 69 / 25 -> 70 / 24 -> 73 / 22; without the marker
// 255 / 35 -> 260 / 32 -> 261 / 32. The other way round (a chosen outline whose band inside it
// lies below its level taken in by one side) lost books: 261 / 27. Two adjacent sides moved out
// at once (ChainOptions::widen_two_sides): a frame printed a few pixels inside a cover's
// low-contrast border, whose outer edge two of the outline's sides took (VTK scenes 68, 69).
void widenToLevelBands(std::vector<StereoMatch>* kept, const std::vector<StereoMatch>& all,
                       const ViewResult& left, const stereo::HeightMap& heights,
                       const cv::Mat& grey_L, const cv::Mat& grey_R,
                       const camera::StereoCalibration& calib, const stereo::Plane& desk,
                       const ChainOptions& o) {
  // A band of a few pixels lies in the matcher's blur across the border (a 5 px window at half
  // the chain's working width): no height of its own. Found / false over six sets (scenes
  // 1-100, seeds 101-200, noise seeds 1000 and 2000, 60 lx, without the marker): 4 px against
  // 6 px +4 / -4, the mean position error 0.00-0.07 mm larger; 3 px +5 / -5 and 0.07-0.11 mm;
  // 10 px one book fewer and one false detection more on each of the first two.
  const double min_band_px = 4.0;
  const cv::Matx33d F = calib.fundamental();
  const cv::Vec3d C_L = camera::StereoCalibration::cameraCentre(calib.P_L);
  for (StereoMatch& m : *kept) {
    const Quad q = m.leftCorners(left);
    const std::optional<double> top = interiorHeight(heights, q);
    if (!top || !m.height) continue;
    // The band's width when `outer` is `q` with one side moved out over a band at its level,
    // wider than `than` and clear of the other chosen books (but for those stacked with m);
    // else 0. `n`: outer's stereo match, whose moved side stereo can place by itself.
    std::optional<std::vector<Quad>> faces;
    // Whether side n_side of the stereo match n (m's side `side` moved out) lies at m's and n's
    // top height in 3D, beyond a side whose face the camera does not see. Beyond a seen face
    // (widen_over_seen_faces), the outer side may be the cover board's edge a few millimetres
    // down the face (docs/paper-notes.md, twenty-first session): less than 1.5 same_plane_m below
    // the top and not above it, and the box model must prefer n: a face bottom clearly seen below
    // n's side (above 1 - max_below_evidence), by side_face_margin more than below m's.
    auto outerSideOnTop = [&](const StereoMatch& n, int side, int n_side) {
      if (!o.widen_by_side_height || !n.height) return false;
      const bool seen = sideFaceFacesCamera(m.book.corners_world, side, C_L);
      if (seen && !o.widen_over_seen_faces) return false;
      const auto hk = sideLineHeight(n.book.left, n.book.right, n_side, calib, F, desk,
                                     o.side_line_min_sin);
      if (!hk) return false;
      if (!seen) {
        const double tol = 0.5 * o.same_plane_m;
        return std::abs(*hk - *m.height) < tol && std::abs(*hk - *n.height) < tol;
      }
      const double drop = 1.5 * o.same_plane_m;
      if (!(*hk > *m.height - drop && *hk < *m.height + 0.5 * o.same_plane_m &&
            std::abs(*hk - *n.height) < drop))
        return false;
      const auto e_m =
          faceBottomEvidence(m.book.corners_world, side, left, calib, desk, o.side_faces);
      const auto e_n =
          faceBottomEvidence(n.book.corners_world, n_side, left, calib, desk, o.side_faces);
      return e_m && e_n && *e_n > 1.0 - o.side_faces.max_below_evidence &&
             *e_n >= *e_m + o.side_face_margin;
    };
    auto levelBand = [&](const Quad& outer, double than, const StereoMatch* n = nullptr) {
      // One side moved out, or two adjacent ones (a printed frame inside the cover, whose outer
      // edge two of the outline's sides took): every band at the outline's level.
      std::vector<int> sides;
      bool on_top = false;  // the outer side measured at the top's height
      int outer_side = -1;
      if (const int side = oneSideMovedOut(q, outer, &outer_side); side >= 0) {
        sides = {side};
        on_top = n && outerSideOnTop(*n, side, outer_side);
      } else if (const int k = o.widen_two_sides ? twoSidesMovedOut(q, outer) : -1; k >= 0) {
        // Not where the outline's own box puts "top + side faces": two moved sides may be a thin
        // book's faces, whose heights stay within same_plane_m of its top.
        if (!faces) faces = sideFaceOutlines(m.book.corners_world, q, calib, desk, o.side_faces);
        for (const Quad& f : *faces)
          if (maxCornerDistance(outer, f) < o.side_face_match_px) return 0.0;
        sides = {k, (k + 1) % 4};
      } else {
        return 0.0;
      }
      double width = 1e300;
      for (const int side : sides) {
        const LevelBand band = bandAtLevel(heights, q, outer, side, *top, o.same_plane_m);
        if (band.width_px < min_band_px || !(band.level > o.max_surface_beyond || on_top))
          return 0.0;
        width = std::min(width, band.width_px);
      }
      if (width <= than) return 0.0;
      for (const StereoMatch& k : *kept)
        if (&k != &m && smallerOverlap(k.leftCorners(left), outer) > o.max_overlap) {
          // Unless k lies under m or on it (another plane) and m overlaps it already: the
          // selection let the two overlap as a stack (ChainOptions::widen_over_stacks).
          const bool stacked = o.widen_over_stacks && k.height &&
                               std::abs(*k.height - *m.height) > o.same_plane_m &&
                               smallerOverlap(k.leftCorners(left), q) > o.max_overlap;
          if (!stacked) return 0.0;
        }
      return width;
    };
    const StereoMatch* widest = nullptr;
    double widest_px = 0;
    for (const StereoMatch& n : all) {
      if (!n.height || std::abs(*n.height - *m.height) > o.same_plane_m) continue;
      if (const double w = levelBand(n.leftCorners(left), widest_px, &n); w > 0) {
        widest = &n;
        widest_px = w;
      }
    }
    if (widest) {
      m = *widest;
      continue;
    }
    const auto plane = stereo::fitPlane({m.book.corners_world.begin(), m.book.corners_world.end()}, C_L);
    if (!plane) continue;
    std::optional<StereoMatch> from_left;
    for (size_t i = 0; i < left.positives.size(); ++i) {
      // "Top + side face" outlines are books only as the lift makes them (book_selection.cpp).
      // Unless the camera does not see a face beyond the side it moves out: then what the
      // outline takes in there is no face (ChainOptions::widen_unseen_face_outlines).
      const Quad& outer = left.positives[i].corners;
      if (left.positives[i].candidate.side_face_side >= 0) {
        const int side = oneSideMovedOut(q, outer);
        if (!o.widen_unseen_face_outlines || side < 0 ||
            sideFaceFacesCamera(m.book.corners_world, side, C_L))
          continue;
      }
      const double w = levelBand(outer, widest_px);
      if (!(w > 0)) continue;
      const std::vector<cv::Point2d> il = calib.undistortLeft(toVec(outer));
      std::vector<cv::Point2d> ir;
      for (const cv::Point2d& x : il)
        if (const auto X = stereo::backProject(calib.P_L, x, *plane))
          ir.push_back(camera::StereoCalibration::project(calib.P_R, *X));
      if (ir.size() != 4) continue;
      const Quad dr = toQuad(calib.distortRight(ir));
      const auto book = stereo::reconstructBook(calib, F, toQuad(il), toQuad(ir), grey_L, grey_R,
                                                outer, dr, o.stereo);
      if (!book) continue;
      StereoMatch n = m;  // keeps m's right index: the right view has no outline of its own here
      n.left = static_cast<int>(i);
      n.outline_left.reset();
      n.book = *book;
      n.image_right = dr;
      n.height = stereo::meanHeight(desk, book->corners_world);
      from_left = std::move(n);
      widest_px = w;
    }
    if (from_left) m = *std::move(from_left);
  }
}

// Without a desk plane (an explicit ROI on a desk that could not be measured, e.g. one without
// texture), each chosen outline's heights are taken against its own top, with surfaceBeyond's
// rule: a print on a flat surface (a chessboard's squares, a sheet's frame) has the same surface
// beyond its sides, a book's top ends at them. Matches count only where the surface has texture
// of its own, and the strips begin beyond the matching window's reach from the border: on a
// plain background the matcher carries the top's border across it. Nothing is dropped where
// the map cannot tell. Real chessboard pairs as scenes: 66 -> 12 books reported; simulated desks
// without a desk plane, scenes 1-40: 76 / 77 -> 75 / 66 found / false (docs/paper-notes.md).
void dropFlatPrints(std::vector<StereoMatch>* kept, StereoResult* res, const cv::Mat& grey_L,
                    const cv::Mat& grey_R, const camera::StereoCalibration& calib, const ChainOptions& o) {
  const cv::Vec3d eye = camera::StereoCalibration::cameraCentre(calib.P_L);
  stereo::HeightMapOptions around = o.height_map;
  around.min_height_m = -o.no_desk_depth_below_m;
  around.max_height_m = o.no_desk_depth_above_m;
  around.min_texture = o.no_desk_min_texture;
  std::vector<StereoMatch> whole;
  for (StereoMatch& m : *kept) {
    const Quad& q = m.leftCorners(res->left);
    const auto top = stereo::fitPlane({m.book.corners_world.begin(), m.book.corners_world.end()}, eye);
    bool flat = false;
    if (top) {
      std::vector<cv::Point2f> corners(q.begin(), q.end());
      const cv::Rect box = cv::boundingRect(corners);
      const int grow = static_cast<int>(0.3 * std::max(box.width, box.height)) + 8;
      try {
        const stereo::HeightMap map(grey_L, grey_R, calib, *top,
                                    cv::Rect(box.x - grow, box.y - grow, box.width + 2 * grow, box.height + 2 * grow),
                                    around);
        // The strips begin beyond the matching window's reach (delivered pixels).
        flat = surfaceBeyond(map, q, o.same_plane_m, std::max(4.0, map.windowReachPx())) >
               o.max_surface_beyond;
      } catch (const Error&) {
        // no heights (a pair the rectification refuses, an outline at the image border)
      }
    }
    if (flat)
      res->dropped_parts_left.push_back(q);
    else
      whole.push_back(std::move(m));
  }
  *kept = std::move(whole);
}

}  // namespace

// A chosen outline whose surface runs on beyond one of its sides is a part of something larger
// (a cover's print or a part cut off by a band, when the whole cover had no outline of its own):
// first widened to an outline out to the border where one exists (widenToLevelBands), else
// dropped and listed in res->dropped_parts_left (level_surfaces.h, surfaceBeyond).
// On demo --scenes 100: 260 / 41 -> 260 / 26 found / false; seeds 101-200 252 / 45 -> 252 / 34;
// other sensor noise (--noise-seed 1000) 255 / 47 -> 255 / 35; 40 scenes at 60 lx 67 / 38 ->
// 67 / 27. Taken before the selection instead, other parts and inner outlines of the same book
// won in their place (262 / 33 on scenes 1-100). Two books of one thickness side by side look
// like one surface to the matcher at its resolution: 0.85 (at 0.8 one book was lost on each of
// the first two sets, scene 63's beside another of its thickness).
void dropCoverParts(std::vector<StereoMatch>* kept, StereoResult* res, const cv::Mat& grey_L,
                    const cv::Mat& grey_R, const camera::StereoCalibration& calib,
                    const ChainOptions& o, const std::vector<StereoMatch>& all,
                    std::optional<stereo::HeightMap>* heights_out,
                    std::vector<Quad>* seen_through, CoverHeights* reuse) {
  if (!o.height_map.enabled || !(o.max_surface_beyond < 1) || kept->empty()) return;
  if (!res->desk_plane) {
    dropFlatPrints(kept, res, grey_L, grey_R, calib, o);
    return;
  }
  // Matched only around the chosen outlines, as far out as surfaceBeyond looks (a quarter of an
  // outline's extent) and a margin.
  cv::Rect region;
  for (const StereoMatch& m : *kept) {
    std::vector<cv::Point2f> corners;
    for (const cv::Point2d& c : m.leftCorners(res->left)) corners.emplace_back(c);
    const cv::Rect box = cv::boundingRect(corners);
    const int grow = static_cast<int>(0.3 * std::max(box.width, box.height)) + 8;
    const cv::Rect r(box.x - grow, box.y - grow, box.width + 2 * grow, box.height + 2 * grow);
    region = region.empty() ? r : (region | r);
  }
  std::optional<stereo::HeightMap> heights;
  if (reuse && reuse->map && (reuse->region & region) == region) {
    heights = reuse->map;
  } else {
    try {
      heights.emplace(grey_L, grey_R, calib, *res->desk_plane, region, o.height_map);
    } catch (const Error&) {
      // A pair the rectification refuses (cameras one above the other) or outlines outside the
      // image: no heights, nothing is dropped.
      return;
    }
    if (reuse && !reuse->map) {
      reuse->region = region;
      reuse->map = heights;
    }
  }
  widenToLevelBands(kept, all, res->left, *heights, grey_L, grey_R, calib, *res->desk_plane, o);
  std::vector<StereoMatch> whole;
  for (StereoMatch& m : *kept) {
    const Quad& q = m.leftCorners(res->left);
    if (surfaceBeyond(*heights, q, o.same_plane_m) > o.max_surface_beyond)
      res->dropped_parts_left.push_back(q);
    else
      whole.push_back(std::move(m));
  }
  // A top hides what lies below it inside its outline: an outline with the desk or a lower book
  // seen over more than max_interior_below of its interior is no book (two books' borders
  // joined across the desk between them, an outline from one book's side to another's).
  if (o.max_interior_below < 1)
    whole.erase(std::remove_if(whole.begin(), whole.end(),
                               [&](const StereoMatch& m) {
                                 const bool below =
                                     m.height && interiorBelow(*heights, m.leftCorners(res->left), *m.height) >
                                                     o.max_interior_below;
                                 if (below && seen_through) seen_through->push_back(m.leftCorners(res->left));
                                 return below;
                               }),
                whole.end());
  *kept = std::move(whole);
  if (heights_out) *heights_out = std::move(heights);
}

namespace {

// Side i of a (from a[i] to a[i+1]) and side j of b lie on one line.
bool collinear(const Quad& a, int i, const Quad& b, int j, double tol_px) {
  const cv::Point2d p = a[i], q = a[(i + 1) % 4];
  const cv::Point2d d = (q - p) / std::max(1e-9, cv::norm(q - p)), n(-d.y, d.x);
  const cv::Point2d r = b[j], t = b[(j + 1) % 4];
  if (std::abs((r - p).dot(n)) > tol_px || std::abs((t - p).dot(n)) > tol_px) return false;
  const cv::Point2d e = (t - r) / std::max(1e-9, cv::norm(t - r));
  return std::abs(d.x * e.y - d.y * e.x) < std::sin(3.0 * CV_PI / 180.0);
}

}  // namespace

std::vector<PartsUnion> adjoiningUnions(const Quad& qa, const Quad& qb) {
  std::vector<PartsUnion> out;
  for (int i = 0; i < 2; ++i)
    for (int jj = 0; jj < 4; ++jj) {
      // Sides i and i+2 of A on the lines of sides jj and jj+2 of B (either direction).
      if (!collinear(qa, i, qb, jj, 2.5) || !collinear(qa, i + 2, qb, (jj + 2) % 4, 2.5)) continue;
      // Extremes along the shared direction, corner by corner.
      const cv::Point2d d = qa[(i + 1) % 4] - qa[i];
      const auto at = [&](PartsUnion::Corner c) { return (c.first == 0 ? qa : qb)[c.second]; };
      // Line 1 holds A[i], A[i+1], B[jj], B[jj+1]; line 2 A[i+2], A[i+3], B[jj+2], B[jj+3].
      auto extreme = [&](const std::array<PartsUnion::Corner, 4>& cand, bool lowest) {
        PartsUnion::Corner best = cand[0];
        double bv = 0;
        for (size_t k = 0; k < cand.size(); ++k) {
          const double v = at(cand[k]).dot(d);
          if (k == 0 || (lowest ? v < bv : v > bv)) bv = v, best = cand[k];
        }
        return best;
      };
      const std::array<PartsUnion::Corner, 4> l1 = {{{0, i}, {0, (i + 1) % 4}, {1, jj}, {1, (jj + 1) % 4}}};
      const std::array<PartsUnion::Corner, 4> l2 = {{{0, (i + 2) % 4}, {0, (i + 3) % 4}, {1, (jj + 2) % 4}, {1, (jj + 3) % 4}}};
      PartsUnion u;
      u.from = {extreme(l1, true), extreme(l1, false), extreme(l2, false), extreme(l2, true)};
      // The parts must touch: the union is barely longer than the two together.
      const double len_a = std::abs((qa[(i + 1) % 4] - qa[i]).dot(d)) / cv::norm(d);
      const double len_b = std::abs((qb[(jj + 1) % 4] - qb[jj]).dot(d)) / cv::norm(d);
      const double len_u = std::abs((at(u.from[1]) - at(u.from[0])).dot(d)) / cv::norm(d);
      if (len_u > len_a + len_b + 10.0) continue;
      for (int k = 0; k < 4; ++k) u.corners[k] = at(u.from[k]);
      if (!isConvex(u.corners)) continue;
      if (signedArea(u.corners) < 0) {
        std::reverse(u.corners.begin(), u.corners.end());
        std::reverse(u.from.begin(), u.from.end());
      }
      const int shift = topLeftShift(u.corners);
      const PartsUnion v = u;
      for (int k = 0; k < 4; ++k) u.corners[k] = v.corners[(k + shift) % 4], u.from[k] = v.from[(k + shift) % 4];
      out.push_back(u);
    }
  return out;
}

std::vector<StereoMatch> mergeCoverParts(std::vector<StereoMatch> kept, const ViewResult& lv,
                                         const cv::Mat& grey_L, const cv::Mat& grey_R,
                                         const camera::StereoCalibration& calib,
                                         const ChainOptions& o) {
  const cv::Matx33d F = calib.fundamental();
  bool merged = true;
  while (merged) {
    merged = false;
    for (size_t a = 0; a < kept.size() && !merged; ++a)
      for (size_t b = a + 1; b < kept.size() && !merged; ++b) {
        const StereoMatch& A = kept[a];
        const StereoMatch& B = kept[b];
        const cv::Matx33d& R = A.book.frame.R;
        const cv::Vec3d nA(R(0, 2), R(1, 2), R(2, 2));
        if (std::abs(nA.dot(B.book.frame.origin - A.book.frame.origin)) > o.same_plane_m) continue;
        for (const PartsUnion& u : adjoiningUnions(A.leftCorners(lv), B.leftCorners(lv))) {
          // The right view's corners that correspond to the union's left ones.
          Quad ur;
          for (int k = 0; k < 4; ++k) ur[k] = (u.from[k].first == 0 ? A : B).image_right[u.from[k].second];
          const Quad il = toQuad(calib.undistortLeft(toVec(u.corners)));
          const Quad ir = toQuad(calib.undistortRight(toVec(ur)));
          auto book = stereo::reconstructBook(calib, F, il, ir, grey_L, grey_R, u.corners, ur, o.stereo);
          if (!book) continue;
          StereoMatch m = A;
          m.book = *book;
          m.image_right = ur;
          m.outline_left = u.corners;
          kept[a] = m;
          kept.erase(kept.begin() + static_cast<long>(b));
          merged = true;
          break;
        }
      }
  }
  return kept;
}

}  // namespace rovis::pipeline
