#include "pipeline/book_selection.h"

#include <algorithm>
#include <array>
#include <numeric>

#include "pipeline/side_faces.h"

namespace rovis::pipeline {

void promoteNestedTies(std::vector<int>* order, const std::function<double(int)>& rank,
                       double fraction, const std::function<bool(int, int)>& nests) {
  std::vector<bool> moved(order->size(), false);
  for (size_t k = 0; k + 1 < order->size(); ++k) {
    const int a = (*order)[k];
    for (size_t l = k + 1; l < order->size(); ++l) {
      const int b = (*order)[l];
      if (!(rank(a) - rank(b) <= fraction * std::abs(rank(a)))) break;
      if (moved[static_cast<size_t>(b)] || !nests(a, b)) continue;
      std::rotate(order->begin() + static_cast<long>(k), order->begin() + static_cast<long>(l),
                  order->begin() + static_cast<long>(l) + 1);  // b now at k, a at k + 1
      moved[static_cast<size_t>(b)] = true;
      break;
    }
  }
}

namespace {

// Directions within 3 degrees of each other (either way round).
bool nearlyParallel(const cv::Point2d& da, const cv::Point2d& db) {
  return std::abs(da.x * db.y - da.y * db.x) / (cv::norm(da) * cv::norm(db)) < std::sin(3.0 * CV_PI / 180.0);
}

}  // namespace

// `outer` is `inner` with one side moved outwards: two corners within 2 px of inner's, the other
// two on a side parallel (within 3 degrees) to inner's, and inner inside outer. Returns that
// side of inner (from corner i to i + 1), or -1.
int oneSideMovedOut(const Quad& inner, const Quad& outer, int* outer_side) {
  int shift = 0;
  maxCornerDistance(inner, outer, &shift);  // the cyclic correspondence of the corners
  auto at = [&](int i) { return outer[(i + shift) % 4]; };
  int same = 0, moved = -1;
  for (int i = 0; i < 4; ++i) {
    if (cv::norm(inner[i] - at(i)) < 2.0) ++same;
    if (cv::norm(inner[i] - at(i)) >= 2.0 && cv::norm(inner[(i + 1) % 4] - at(i + 1)) >= 2.0) moved = i;
  }
  if (same != 2 || moved < 0) return -1;
  if (!nearlyParallel(inner[(moved + 1) % 4] - inner[moved], at(moved + 1) - at(moved)) ||
      !quadInside(inner, outer, 2.0))
    return -1;
  if (outer_side) *outer_side = (moved + shift) % 4;
  return moved;
}

int twoSidesMovedOut(const Quad& inner, const Quad& outer) {
  int shift = 0;
  maxCornerDistance(inner, outer, &shift);
  auto at = [&](int i) { return outer[(i + shift) % 4]; };
  // Distance of p from the line through a and b.
  auto off = [](const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b) {
    const cv::Point2d d = b - a;
    return std::abs(d.x * (p.y - a.y) - d.y * (p.x - a.x)) / cv::norm(d);
  };
  for (int k = 0; k < 4; ++k) {
    const int c0 = k, c1 = (k + 1) % 4, c2 = (k + 2) % 4, c3 = (k + 3) % 4;
    // c3 stays; c0 slides along inner's side c3 -> c0, c2 along side c2 -> c3; c1 moves out.
    if (!(cv::norm(inner[c3] - at(c3)) < 2.0)) continue;
    if (cv::norm(inner[c0] - at(c0)) < 2.0 || cv::norm(inner[c2] - at(c2)) < 2.0) continue;
    if (!(off(at(c0), inner[c3], inner[c0]) < 1.5 && off(at(c2), inner[c2], inner[c3]) < 1.5)) continue;
    if (!nearlyParallel(inner[c1] - inner[c0], at(c1) - at(c0)) ||
        !nearlyParallel(inner[c2] - inner[c1], at(c2) - at(c1)))
      continue;
    if (quadInside(inner, outer, 2.0)) return k;
  }
  return -1;
}

bool sideFaceFacesCamera(const Corners3& top, int k, const cv::Vec3d& C) {
  const cv::Vec3d centre = 0.25 * (top[0] + top[1] + top[2] + top[3]);
  const cv::Vec3d up = (top[1] - top[0]).cross(top[3] - top[0]);
  cv::Vec3d out = (top[(k + 1) % 4] - top[k]).cross(up);
  if (out.dot(top[k] - centre) < 0) out = -out;
  return out.dot(C - top[k]) > 0;
}

std::vector<int> selectBooks(const std::vector<StereoMatch>& m, const ViewResult& lv,
                             const ViewResult& rv, const camera::StereoCalibration& calib,
                             const std::optional<stereo::Plane>& desk, const ChainOptions& o,
                             const cv::Mat& grey_L, const cv::Mat& grey_R) {
  const auto& PL = lv.positives;
  const size_t n = m.size();
  std::vector<bool> dropped(n, false);
  // Side-face evidence (sideFaceEvidence, 1 without a desk plane) of each match's top, computed
  // when first asked (most matches are never compared by it), on two tops: its corners, and the
  // left corners at the height of the level plane that carries its cover best onto the right view
  // (ChainOptions::selection_level_grid; where that correlation finds a height). Two matches are
  // compared on their level tops where both have one, else on their corners: evidence from
  // different kinds of top does not compare (a dark cover without a level height of its own
  // lost to a part of it whose badly matched corners the level height had put right).
  std::vector<double> side(n, -1.0), side_level(n, -1.0);
  std::vector<int> has_level(n, -1);  // -1 not computed, 0 no, 1 yes
  std::vector<Corners3> level_top(n);
  auto hasLevel = [&](size_t i) {
    if (has_level[i] < 0) {
      has_level[i] = 0;
      // Only for a top whose corners agree on a flat top (within level_cover_spread_m): corners
      // further apart come from a right outline on other lines, whose level top would flatter
      // the match while its reported depth stays its corners' (evaluation sweep pair 20, 23.5 lx:
      // such a part of a dark cover, its corners 3.0-6.7 cm above the desk, won and was
      // reported 39 mm off).
      const auto spread = [&] {
        const auto [lo, hi] = heightRange(m[i].book.corners_world, *desk);
        return hi - lo;
      };
      if (desk && o.selection_level_grid > 0 && spread() <= o.level_cover_spread_m)
        if (const auto t = levelTop(m[i], calib, grey_L, grey_R, *desk, o.selection_level_grid)) {
          level_top[i] = *t;
          has_level[i] = 1;
        }
    }
    return has_level[i] == 1;
  };
  auto onLevel = [&](size_t a, size_t b) { return hasLevel(a) && hasLevel(b); };
  auto topOf = [&](size_t i, bool level) -> const Corners3& {
    return level ? level_top[i] : m[i].book.corners_world;
  };
  auto sideEvidence = [&](size_t i, bool level) {
    std::vector<double>& e = level ? side_level : side;
    if (e[i] < 0) e[i] = desk ? sideFaceEvidence(topOf(i, level), lv, calib, *desk, o.side_faces) : 1.0;
    return e[i];
  };
  // An outline that the box of another outline's top face explains as "top + side face(s)" is
  // replaced by that top face when that box's side faces are clearly better seen than those
  // the outline's own box predicts (see side_faces.h).
  // ... or when a side of the outline lies on the desk in 3D (sideLineHeight): a face's bottom.
  std::vector<int> desk_side(n, -1);  // -1 not computed, 0 no, 1 yes
  std::optional<cv::Matx33d> F;       // computed when first needed
  auto onDeskSide = [&](size_t i) {
    if (desk_side[i] < 0) {
      if (!F) F = calib.fundamental();
      const auto sides = sidesOnDesk(m[i].book, calib, *F, *desk, o);
      desk_side[i] = std::find(sides.begin(), sides.end(), true) != sides.end() ? 1 : 0;
    }
    return desk_side[i] == 1;
  };
  // Corner means first, a cheap test before maxCornerDistance (quad.h).
  std::vector<cv::Point2d> centre(n);
  for (size_t b = 0; b < n; ++b) centre[b] = cornerMean(PL[m[b].left].corners);
  if (desk)
    for (size_t a = 0; a < n; ++a) {
      const Quad& qa = m[a].leftCorners(lv);
      // The outlines a's box predicts, from either top (computed when first needed).
      std::array<std::optional<std::vector<Quad>>, 2> outlines;
      std::array<std::vector<cv::Point2d>, 2> oc;
      for (size_t b = 0; b < n; ++b) {
        if (a == b || dropped[b]) continue;
        // A "top + side face" outline contains its top (its corners within side_face_match_px
        // of the predicted ones): an outline that does not contain a is none of a's, and neither
        // top nor outline needs computing for it.
        if (!quadInside(qa, PL[m[b].left].corners, o.side_face_match_px + 1.0)) continue;
        const bool level = onLevel(a, b);
        // Where b is "top + side face" its near corners lie on the desk, too far below its far
        // ones for a level top of its own, and the two are compared on their corners; a's box
        // is then also predicted from a's level top when a has one (its corners' heights can be
        // a few millimetres off, which moves a 14 px face's bottom by 8 px: seeds 101-200, scene
        // 150, where the level top predicts it within 2 px) (ChainOptions::face_from_level_top).
        auto explainedFrom = [&](bool from_level) {
          auto& out = outlines[from_level];
          if (!out) {
            out = sideFaceOutlines(topOf(a, from_level), qa, calib, *desk, o.side_faces);
            for (const Quad& q : *out) oc[from_level].push_back(cornerMean(q));
          }
          for (size_t k = 0; k < out->size(); ++k)
            if (cv::norm(centre[b] - oc[from_level][k]) < o.side_face_match_px &&
                maxCornerDistance(PL[m[b].left].corners, (*out)[k]) < o.side_face_match_px)
              return true;
          return false;
        };
        const bool explained = explainedFrom(level) ||
                               (!level && o.face_from_level_top && hasLevel(a) && explainedFrom(true));
        if (explained && (sideEvidence(a, level) >= sideEvidence(b, level) + o.side_face_margin ||
                          onDeskSide(b)))
          dropped[b] = true;
      }
    }
  // An outline that holds two other outlines side by side, each explaining its side faces clearly
  // better than it does and together most of its area, is two books' borders joined across the
  // gap between them (ChainOptions::drop_two_book_outlines). Its interior may show too little of
  // the desk for the dense heights to drop it, and ranked first on edge evidence it displaced
  // both books (seeds 201-300, scene 236).
  if (desk && o.drop_two_book_outlines) {
    std::vector<cv::Rect2d> box(n);  // the left outlines' bounding boxes, tested before quadInside
    for (size_t i = 0; i < n; ++i) box[i] = quadBounds(m[i].leftCorners(lv));
    for (size_t b = 0; b < n; ++b) {
      if (dropped[b]) continue;
      const Quad& qb = m[b].leftCorners(lv);
      const cv::Rect2d grown(box[b].x - 3, box[b].y - 3, box[b].width + 6, box[b].height + 6);
      std::vector<size_t> inside;
      for (size_t a = 0; a < n; ++a)
        if (a != b && !dropped[a] && (box[a] & grown) == box[a] &&
            quadInside(m[a].leftCorners(lv), qb, 3.0))
          inside.push_back(a);
      if (inside.size() < 2) continue;
      const double ab = area(qb);
      // Per outline inside: which of b's sides it runs along (each side of the joined outline
      // runs along a side of one of the two: the books' far and near sides in line, the outer
      // ends' sides; print does not end on a border), and whether it lies at another height than
      // b (print inside a cover lies on it: one of the two must).
      std::vector<unsigned> along(inside.size(), 0);
      std::vector<char> off(inside.size(), 0);
      for (size_t i = 0; i < inside.size(); ++i) {
        const Quad& q = m[inside[i]].leftCorners(lv);
        for (int k = 0; k < 4; ++k) {
          const cv::Point2d p = qb[static_cast<size_t>(k)],
                            e = qb[static_cast<size_t>((k + 1) % 4)];
          const cv::Point2d d = (e - p) * (1.0 / std::max(1e-9, cv::norm(e - p)));
          const cv::Point2d nrm(-d.y, d.x);
          for (int j = 0; j < 4; ++j) {
            const cv::Point2d r = q[static_cast<size_t>(j)],
                              t = q[static_cast<size_t>((j + 1) % 4)];
            if (std::abs((r - p).dot(nrm)) < 2.5 && std::abs((t - p).dot(nrm)) < 2.5 &&
                cv::norm(t - r) > 10)
              along[i] |= 1u << k;
          }
        }
        const size_t a = inside[i];
        off[i] =
            m[a].height && m[b].height && std::abs(*m[a].height - *m[b].height) > o.same_plane_m;
      }
      // The geometric tests first, the side-face evidence (costly) last.
      for (size_t i = 0; i < inside.size() && !dropped[b]; ++i)
        for (size_t j = i + 1; j < inside.size() && !dropped[b]; ++j) {
          if ((along[i] | along[j]) != 15u || !(off[i] || off[j])) continue;
          const size_t a1 = inside[i], a2 = inside[j];
          const Quad& q1 = m[a1].leftCorners(lv);
          const Quad& q2 = m[a2].leftCorners(lv);
          if (!(area(q1) + area(q2) > 0.6 * ab) || !(smallerOverlap(q1, q2) < 0.1)) continue;
          const double eb = sideEvidence(b, false) + o.side_face_margin;
          if (eb <= 1.0 && sideEvidence(a1, false) >= eb && sideEvidence(a2, false) >= eb)
            dropped[b] = true;
        }
    }
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Most edge evidence first (Candidate::evidence), counted in both views: a cover wins over its
  // inner frames and over the parts a spine band cuts it into (same support, longer sides), a
  // book over the outline that runs on along its sides to the desk edge (the gaps count against
  // it). The right view's outline is independent evidence: inner frames won over their cover
  // by a pixel or two of left evidence (78.1 -> 78.8 % found, 21.3 -> 20.3 % false on
  // demo --scenes 100 with both views). Side-face evidence is not part of the rank itself: a
  // dark spine against a shadowed desk has none, while a cover frame inset by a side face's height
  // finds it by coincidence (82 against 77 % of the books found on scenes 101-140 without it); it
  // only decides near-ties (next).
  auto rank = [&](int i) { return m[i].evidence(lv, rv); };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rank(a) > rank(b); });
  // Near-ties: two overlapping outlines whose edge evidence is within rank_tie_fraction (an inner
  // frame and its cover, a band edge and the border) are ordered by the box model instead, when
  // the lower one's side faces are seen clearly better (rank_tie_side_margin). One pass, each
  // outline against the next one in the rank that overlaps it. On demo --scenes 100: 232 / 58
  // found / false against 230 / 59; seeds 101-200: 227 / 59 against 223 / 64; 60 scenes at
  // 60 lx: 93 / 63 against 94 / 62.
  for (size_t k = 0; k + 1 < order.size(); ++k) {
    const int a = order[k];
    // Its next overlapping outline within the window: outlines of other books may lie between
    // in the rank (a book's tie was decided by whether another book's outline ranked between).
    size_t l = k + 1;
    while (l < order.size() && rank(a) - rank(order[l]) <= o.rank_tie_fraction * std::abs(rank(a)) &&
           !(smallerOverlap(m[a].leftCorners(lv), m[order[l]].leftCorners(lv)) > o.max_overlap))
      ++l;
    if (l == order.size()) continue;
    const int b = order[l];
    if (rank(a) - rank(b) <= o.rank_tie_fraction * std::abs(rank(a)) &&
        smallerOverlap(m[a].leftCorners(lv), m[b].leftCorners(lv)) > o.max_overlap &&
        (sideEvidence(static_cast<size_t>(b), onLevel(static_cast<size_t>(a), static_cast<size_t>(b))) >
             sideEvidence(static_cast<size_t>(a), onLevel(static_cast<size_t>(a), static_cast<size_t>(b))) +
                 o.rank_tie_side_margin ||
         (desk && onDeskSide(static_cast<size_t>(a)) && !onDeskSide(static_cast<size_t>(b)))))
      std::swap(order[k], order[l]);
  }
  // Nested near-ties: an outline and the one that has one of its sides moved outwards, parallel
  // (a printed band or frame line inside the cover, and the cover's border beyond it). Print
  // lies on the cover, so beyond such a line there is still cover: within nested_tie_fraction of
  // edge evidence, with side faces seen as well, and on a side facing away from the camera, the
  // larger one first. On demo --scenes 100: 253 / 48 -> 257 / 44 found / false; seeds 101-200
  // 246 / 52 -> 251 / 46; the same scenes with other noise (--noise-seed 1000, 2000)
  // 249 / 56 -> 254 / 48 and 246 / 56 -> 253 / 47 (docs/paper-notes.md).
  const cv::Vec3d camera_L = camera::StereoCalibration::cameraCentre(calib.P_L);
  // Whether b's side k (a's side k moved out, oneSideMovedOut) lies at b's top height in stereo
  // (sideLineHeight within same_plane_m), and so far out that a face below a's side k reaching
  // down to it would be nested_tie_face_factor times as tall as a's top lies above the desk: no
  // face of that book ends there. A nearer line (a face's bottom, a cover board's lower edge)
  // stays with the side-face rules: a few pixels of offset are a few millimetres of height, which
  // the stereo height alone does not tell apart (a VTK render's board edge 1.6 mm off).
  // kb: that side in b's corner order (oneSideMovedOut).
  auto outerSideOnTop = [&](size_t a, size_t b, int k, int kb) {
    const Quad& qa = m[a].leftCorners(lv);
    const Quad& qb = m[b].leftCorners(lv);
    // How tall a face below side k would be with its bottom on b's side: the image offset of b's
    // side from a's against the image motion of a's side midpoint dropped by 1 cm.
    const cv::Point2d mid = 0.5 * (qa[k] + qa[(k + 1) % 4]);
    const cv::Point2d dir = qa[(k + 1) % 4] - qa[k];
    const cv::Point2d normal = cv::Point2d(-dir.y, dir.x) * (1.0 / (cv::norm(dir) + 1e-12));
    const double offset = std::abs((0.5 * (qb[kb] + qb[(kb + 1) % 4]) - mid).dot(normal));
    const Corners3& X = m[a].book.corners_world;
    const cv::Vec3d M = 0.5 * (X[static_cast<size_t>(k)] + X[static_cast<size_t>((k + 1) % 4)]);
    const double per_cm = std::abs((camera::StereoCalibration::project(calib.P_L, M - 0.01 * desk->n) -
                                    camera::StereoCalibration::project(calib.P_L, M))
                                       .dot(normal));
    const double h = stereo::meanHeight(*desk, X);
    if (!(per_cm > 1e-6) || !(h > 0) || offset / per_cm * 0.01 < o.nested_tie_face_factor * h) return false;
    if (!F) F = calib.fundamental();
    const auto hk = sideLineHeight(m[b].book.left, m[b].book.right, kb, calib, *F, *desk, o.side_line_min_sin);
    // On the top: the outer side, the outer top and the inner top at one height.
    const double tol = 0.5 * o.same_plane_m;
    const double hb = stereo::meanHeight(*desk, m[b].book.corners_world);
    return hk && std::abs(*hk - hb) < tol && std::abs(hb - h) < tol && std::abs(*hk - h) < tol;
  };
  auto nests = [&](int a, int b) {  // b is a with a side moved out, by the rule above
    const Quad& qa = m[a].leftCorners(lv);
    const Quad& qb = m[b].leftCorners(lv);
    if (!(rank(a) - rank(b) <= o.nested_tie_fraction * std::abs(rank(a))) ||
        !(area(qa) > o.nested_tie_min_area * area(qb)))
      return false;
    int side_b = -1;
    const int side = oneSideMovedOut(qa, qb, &side_b);  // cheap; the side-face evidence is not
    if (side < 0 ||
        sideEvidence(static_cast<size_t>(b), onLevel(static_cast<size_t>(a), static_cast<size_t>(b))) <
            sideEvidence(static_cast<size_t>(a), onLevel(static_cast<size_t>(a), static_cast<size_t>(b))) - 0.05)
      return false;
    // Beyond a side whose face the camera sees, the outer line can be that face's bottom
    // ("top + side face"; a book lying on a book shows it ending on the lower one, where the
    // desk-plane box model does not look): the side-face rules decide there, unless stereo
    // puts the outer line at the top's height (a band printed along that side of the cover).
    if (!sideFaceFacesCamera(m[a].book.corners_world, side, camera_L)) return area(qa) > 0.8 * area(qb);
    // The right view must show the same nesting (else the moved side's height mixes two lines).
    return o.nested_tie_by_height && desk && m[a].right >= 0 && m[b].right >= 0 &&
           oneSideMovedOut(m[a].image_right, m[b].image_right) == side &&
           outerSideOnTop(static_cast<size_t>(a), static_cast<size_t>(b), side, side_b);
  };
  // Every outline within the tie window below it, not only its neighbour in the rank: other
  // outlines of the same book often lie in between. Each outline moves up at most once.
  if (o.nested_tie_fraction > 0) promoteNestedTies(&order, rank, o.nested_tie_fraction, nests);
  std::vector<int> kept;
  for (int i : order) {
    if (dropped[i]) continue;
    bool keep = true;
    for (int k : kept) {
      if (m[i].right >= 0 && m[k].right == m[i].right) {
        keep = false;
        break;
      }
      const double ov = smallerOverlap(m[k].leftCorners(lv), m[i].leftCorners(lv));
      if (ov <= o.max_overlap) continue;
      // One surface: with the desk known, both tops at the same height above it (books lie
      // flat, while an outline strung across two books at different heights is tilted by up to
      // max_tilt_deg, and a book under it can lie in its tilted plane though 2 cm lower).
      // Without the desk, m[i]'s origin in m[k]'s plane. On demo --scenes 100: 246 / 52 ->
      // 248 / 52 found / false (3 books gained, 1 lost); seeds 101-200 241 / 57 either way;
      // 40 scenes at 60 lx 65 / 37 -> 65 / 38.
      double gap;
      if (m[i].height && m[k].height) {
        gap = std::abs(*m[i].height - *m[k].height);
      } else {
        const cv::Matx33d& R = m[k].book.frame.R;
        const cv::Vec3d nk(R(0, 2), R(1, 2), R(2, 2));
        gap = std::abs(nk.dot(m[i].book.frame.origin - m[k].book.frame.origin));
      }
      if (gap < o.same_plane_m || ov > o.max_stack_overlap) {
        keep = false;
        break;
      }
      // Different planes: a book lying on a book. Then the upper one's side faces end on the
      // lower one's top, where its box model puts them; outlines strung between the edges of a
      // stack at some other height do not show that.
      if (desk) {
        const bool i_upper = desk->signedDistance(m[i].book.frame.origin) > desk->signedDistance(m[k].book.frame.origin);
        const StereoMatch& up = i_upper ? m[i] : m[k];
        const StereoMatch& low = i_upper ? m[k] : m[i];
        stereo::Plane support = *desk;
        support.d += desk->signedDistance(low.book.frame.origin);
        if (sideFaceEvidence(up.book.corners_world, lv, calib, support, o.side_faces) < o.min_stack_evidence) {
          keep = false;
          break;
        }
      }
    }
    if (keep) kept.push_back(i);
  }
  return kept;
}

}  // namespace rovis::pipeline
