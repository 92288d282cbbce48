// Stereo correspondence of the classified outlines (matchOutlines) and what it needs: the
// one-side repair, the physical checks against the desk plane, a match's level top. The
// selection among the matches is book_selection.cpp; both are declared in book_selection.h.
#include <algorithm>
#include <array>

#include <opencv2/imgproc.hpp>

#include "pipeline/book_selection.h"
#include "pipeline/side_faces.h"
#include "stereo/cover_plane.h"

namespace rovis::pipeline {
namespace {

// Fraction of the segment a-b (delivered pixels, inner 80 %, 1 px steps) with an edge pixel of
// the view within support_tolerance_px whose gradient lies across the segment (alignment_tol_deg),
// as the features count a side's support.
double edgeSupport(const ViewResult& v, const features::FeatureOptions& f, cv::Point2d a, cv::Point2d b) {
  const auto& sg = v.segmentation;
  // A result mapped back to delivered pixels keeps its edges but not its derivatives.
  if (sg.dx.size() != sg.edges.size() || sg.dy.size() != sg.edges.size()) return 0.0;
  a -= cv::Point2d(v.roi.rect.tl());
  b -= cv::Point2d(v.roi.rect.tl());
  const double len = cv::norm(b - a);
  if (len < 10) return 0.0;
  const cv::Point2d d = (b - a) / len, n(-d.y, d.x);
  const double cos_tol = std::cos(f.alignment_tol_deg * CV_PI / 180.0);
  int backed = 0, total = 0;
  for (double t = 0.1 * len; t <= 0.9 * len; t += 1.0) {
    const cv::Point2d p = a + d * t;
    ++total;
    bool hit = false;
    for (double off = -f.support_tolerance_px; off <= f.support_tolerance_px + 1e-9 && !hit; off += 0.5) {
      const cv::Point q(cvRound(p.x + n.x * off), cvRound(p.y + n.y * off));
      if (q.x < 0 || q.y < 0 || q.x >= sg.edges.cols || q.y >= sg.edges.rows) continue;
      hit = sg.edges.at<uchar>(q) && segmentation::aligned(sg.dx.at<short>(q), sg.dy.at<short>(q), n.x, n.y, cos_tol);
    }
    backed += hit;
  }
  return total > 0 ? static_cast<double>(backed) / total : 0.0;
}

// The top the side-face steps of matchOutlines reason about: the match's corners, or, when
// their heights above the desk lie more than `max_spread_m` apart (a flat top with a corner off
// in one view), its levelTop() where there is one.
Corners3 sideFaceTop(const StereoMatch& m, const camera::StereoCalibration& calib,
                     const cv::Mat& grey_L, const cv::Mat& grey_R, const stereo::Plane& desk,
                     double max_spread_m) {
  const Corners3& P = m.book.corners_world;
  const auto [lo, hi] = heightRange(P, desk);
  if (hi - lo <= max_spread_m) return P;
  return levelTop(m, calib, grey_L, grey_R, desk, stereo::LevelCoverOptions{}.grid).value_or(P);
}

// Side k of `q` (ideal pixels of the view with projection P) lies where the bottom edge of the
// side face below the top edge A-B (world, at height h above the desk) would be: the top's
// border there has no contrast against its side face in this view (a spine of the cover's
// colour lit as brightly as the cover), while the side face's bottom against the desk has.
// Both ends within the side-face search (SideFaceOptions: search_px, or search_fraction of the
// face's image height, at least min_band_px high) of the predicted bottom line.
bool isFaceBottom(const Quad& q, int k, const cv::Vec3d& A, const cv::Vec3d& B,
                  const cv::Matx34d& P, const stereo::Plane& desk, double h,
                  const SideFaceOptions& so) {
  const cv::Point2d a = camera::StereoCalibration::project(P, A);
  const cv::Point2d b = camera::StereoCalibration::project(P, B);
  const cv::Point2d fa = camera::StereoCalibration::project(P, A - desk.n * h);
  const cv::Point2d fb = camera::StereoCalibration::project(P, B - desk.n * h);
  const double band = std::min(cv::norm(fa - a), cv::norm(fb - b));
  if (band < so.min_band_px) return false;
  const cv::Vec3d bottom = lineThrough(fa, fb);
  const double norm = std::hypot(bottom[0], bottom[1]);
  if (!(norm > 0)) return false;
  const double tol = std::max(so.search_px, so.search_fraction * band);
  for (const cv::Point2d& c : {q[k], q[(k + 1) % 4]})
    if (std::abs(bottom[0] * c.x + bottom[1] * c.y + bottom[2]) / norm > tol) return false;
  return true;
}

}  // namespace

std::array<bool, 4> sidesOnDesk(const stereo::StereoBook& book, const camera::StereoCalibration& calib,
                                const cv::Matx33d& F, const stereo::Plane& desk, const ChainOptions& o) {
  std::array<bool, 4> on{};
  const double h = stereo::meanHeight(desk, book.corners_world);
  for (int k = 0; k < 4; ++k) {
    const auto hk = sideLineHeight(book.left, book.right, k, calib, F, desk, o.side_line_min_sin);
    on[static_cast<size_t>(k)] = hk && *hk < (1 - o.side_line_drop) * h;
  }
  return on;
}

std::pair<double, double> heightRange(const Corners3& X, const stereo::Plane& desk) {
  double lo = desk.signedDistance(X[0]), hi = lo;
  for (const cv::Vec3d& P : X) {
    lo = std::min(lo, desk.signedDistance(P));
    hi = std::max(hi, desk.signedDistance(P));
  }
  return {lo, hi};
}

std::optional<Corners3> levelTop(const StereoMatch& m, const camera::StereoCalibration& calib,
                                 const cv::Mat& grey_L, const cv::Mat& grey_R,
                                 const stereo::Plane& desk, int grid) {
  const auto [lo, hi] = heightRange(m.book.corners_world, desk);
  stereo::LevelCoverOptions lco;
  lco.grid = grid;
  const auto h = stereo::levelCoverHeight(calib, grey_L, grey_R, m.book.left, desk,
                                          std::max(0.0, lo - 0.01), hi + 0.01, lco);
  if (!h) return std::nullopt;
  const stereo::Plane level{desk.n, desk.d + *h};
  const stereo::RayCaster rays(calib.P_L);
  Corners3 on;
  for (int i = 0; i < 4; ++i) {
    const auto X = rays.onPlane(m.book.left[i], level);
    if (!X) return std::nullopt;
    on[i] = *X;
  }
  return on;
}


std::optional<RepairedPair> repairOneSide(const Quad& il, const Quad& ir, const ViewResult& lv,
                                          const ViewResult& rv, const camera::StereoCalibration& calib,
                                          const cv::Matx33d& F, const stereo::Plane& desk,
                                          const ChainOptions& o, double max_shift_px) {
  const std::array<const cv::Matx34d*, 2> Ps = {&calib.P_L, &calib.P_R};
  std::array<camera::Triangulated, 4> t;
  for (int c = 0; c < 4; ++c) t[c] = camera::triangulate(calib.P_L, calib.P_R, il[c], ir[c]);
  std::optional<RepairedPair> best;
  double best_shape = 1e300;
  for (int v = 0; v < 2; ++v) {  // the view whose side is replaced
    const int u = 1 - v;           // the view it is taken from
    for (int k = 0; k < 4; ++k) {
      const camera::Triangulated& t1 = t[(k + 2) % 4];
      const camera::Triangulated& t2 = t[(k + 3) % 4];
      if (!t1.in_front || !t2.in_front) continue;
      // The top is parallel to the desk (books lie flat) through the two corners of the
      // opposite side, which both views agree on.
      const double h = 0.5 * (desk.signedDistance(t1.X) + desk.signedDistance(t2.X));
      if (h < o.min_height_above_desk_m) continue;
      const stereo::Plane top{desk.n, desk.d + h};
      std::array<Quad, 2> q = {il, ir};
      const auto A = stereo::backProject(*Ps[u], q[u][k], top);
      const auto B = stereo::backProject(*Ps[u], q[u][(k + 1) % 4], top);
      if (!A || !B) continue;
      const cv::Vec3d side = lineThrough(camera::StereoCalibration::project(*Ps[v], *A),
                                         camera::StereoCalibration::project(*Ps[v], *B));
      Quad moved;
      if (!replaceSide(q[v], k, side, &moved)) continue;
      const double shift = std::max(cv::norm(moved[k] - q[v][k]), cv::norm(moved[(k + 1) % 4] - q[v][(k + 1) % 4]));
      if (shift < 1.0 || shift > max_shift_px) continue;
      const Quad old = q[v];
      q[v] = moved;
      const auto delivered = v == 0 ? calib.distortLeft(toVec(q[v])) : calib.distortRight(toVec(q[v]));
      if (edgeSupport(v == 0 ? lv : rv, o.features, delivered[k], delivered[(k + 1) % 4]) <
              o.features.min_mean_support &&
          !isFaceBottom(old, k, *A, *B, *Ps[v], desk, h, o.side_faces))
        continue;
      const auto book = stereo::triangulateBook(calib, F, q[0], q[1], o.stereo);
      if (!book) continue;
      const double shape = book->nonplanarity + book->corner_angle_error_deg / 90.0;
      if (shape >= best_shape) continue;
      best_shape = shape;
      best = RepairedPair{q[0], q[1], v};
    }
  }
  return best;
}

double tiltDeg(const stereo::StereoBook& book, const stereo::Plane& desk) {
  const cv::Matx33d& R = book.frame.R;
  const double c = std::abs(R(0, 2) * desk.n[0] + R(1, 2) * desk.n[1] + R(2, 2) * desk.n[2]);
  return std::acos(std::min(1.0, c)) * 180.0 / CV_PI;
}

bool liesOnDesk(const stereo::StereoBook& book, const stereo::Plane& desk, const ChainOptions& o) {
  const auto [lowest, highest] = heightRange(book.corners_world, desk);
  if (lowest < o.min_height_above_desk_m || highest > o.max_height_above_desk_m) return false;
  // Books lie flat on the desk (paper Section III.D), and so do books lying on books.
  return tiltDeg(book, desk) <= o.max_tilt_deg;
}

std::vector<StereoMatch> matchOutlines(const ViewResult& lv, const ViewResult& rv,
                                       const cv::Mat& grey_L, const cv::Mat& grey_R,
                                       const camera::StereoCalibration& calib,
                                       const std::optional<stereo::Plane>& desk,
                                       const ChainOptions& o, DeskSource desk_source,
                                       bool repair_others) {
  const cv::Matx33d F = calib.fundamental();
  const auto& PL = lv.positives;
  const auto& PR = rv.positives;
  std::vector<stereo::EpipolarQuad> ER(PR.size());
  std::vector<double> area_R(PR.size());
  for (size_t j = 0; j < PR.size(); ++j) {
    ER[j] = stereo::EpipolarQuad::right(F, toQuad(calib.undistortRight(toVec(PR[j].corners))));
    area_R[j] = area(ER[j].corners);
  }

  // Cover samples for the appearance check, taken once per outline (and per corner order on the
  // right) instead of once per pair: reconstructBook's quadNcc, in halves.
  std::vector<std::array<std::vector<double>, 4>> samples_R(PR.size());
  camera::TriangulationCache corners(calib.P_L, calib.P_R);
  // The chosen match must be physically plausible on the desk (sets its height), or the outline
  // is dropped.
  auto physical = [&](StereoMatch* m) {
    if (!desk) return true;
    if (!liesOnDesk(m->book, *desk, o)) return false;
    m->height = stereo::meanHeight(*desk, m->book.corners_world);
    return true;
  };
  // Keeps the better-scoring pair (appearance, then epipolar distance); true when it was taken.
  auto offer = [](StereoMatch* best, size_t i, size_t j, const stereo::StereoBook& book, const Quad& dr) {
    const double score = book.ncc - 0.05 * book.epipolar_px;
    if (best->left >= 0 && score <= best->score) return false;
    best->left = static_cast<int>(i);
    best->right = static_cast<int>(j);
    best->book = book;
    best->image_right = dr;
    best->score = score;
    return true;
  };
  // Left outline a lies inside the larger left outline b (a cover part, an inner frame).
  auto inside = [&](int a, int b) {
    return PL[b].candidate.area_px > 1.02 * PL[a].candidate.area_px &&
           overlapFraction(PL[a].corners, PL[b].corners) > 0.95;
  };
  // Left outlines without a partner, with the right outlines (and corner shifts) that failed
  // only the 3D shape, and their epipolar distance.
  struct ShapeFailed {
    double epipolar_px;
    size_t right;
    int shift;
  };
  struct Pending {
    size_t left;
    stereo::EpipolarQuad EL;
    std::vector<ShapeFailed> failed;
    bool implausible = false;  // its best pair fit the shape but could not lie on the desk
    // ... and the other right outlines (and shifts) that fit it, in the order found (collected
    // for repair_others only).
    std::vector<ShapeFailed> others = {};
  };
  std::vector<Pending> pending;
  std::vector<StereoMatch> out;
  for (size_t i = 0; i < PL.size(); ++i) {
    const stereo::EpipolarQuad EL = stereo::EpipolarQuad::left(F, toQuad(calib.undistortLeft(toVec(PL[i].corners))));
    const Quad& il = EL.corners;
    const double area_L = area(il);
    std::vector<double> samples_L;
    StereoMatch best;
    ShapeFailed best_failed{0, 0, 0};
    std::vector<ShapeFailed> shape_failed, passed;
    for (size_t j = 0; j < PR.size(); ++j) {
      // The same outline seen from two points a baseline apart keeps roughly its image area.
      if (area_R[j] < 0.5 * area_L || area_R[j] > 2.0 * area_L) continue;
      int s = 0;
      const double ep = stereo::bestShift(EL, ER[j], &s);
      if (ep > o.stereo.max_epipolar_px) continue;
      Quad ir, dr;
      for (int k = 0; k < 4; ++k) ir[k] = ER[j].corners[(k + s) % 4], dr[k] = PR[j].corners[(k + s) % 4];
      auto book = stereo::triangulateBook(calib, F, il, ir, o.stereo, &corners);
      if (!book) {
        if (desk && (o.repair_max_shift_px > 0 || o.lift_failed_pairs))
          shape_failed.push_back({ep, j, s});
        continue;
      }
      if (samples_L.empty()) samples_L = stereo::sampleQuad(grey_L, PL[i].corners, stereo::kCoverGrid);
      auto& sr = samples_R[j][static_cast<size_t>(s)];
      if (sr.empty()) sr = stereo::sampleQuad(grey_R, dr, stereo::kCoverGrid);
      book->ncc = stereo::sampledNcc(samples_L, sr);
      if (book->ncc < o.stereo.min_ncc) continue;
      if (repair_others) passed.push_back({ep, j, s});
      if (offer(&best, i, j, *book, dr)) {
        best.book.frame = objectFrame(best.book.corners_world);
        best_failed = {ep, j, s};
      }
    }
    if (best.left < 0) {
      if (!shape_failed.empty()) pending.push_back({i, EL, std::move(shape_failed)});
      continue;
    }
    if (physical(&best)) {
      out.push_back(best);
    } else if (desk && o.repair_implausible_max_shift_px > 0) {
      // A top that cannot lie so (a corner below the desk's book height, tilted) may have one
      // side on the wrong line in one view just as a shape that fails: the repair below.
      std::vector<ShapeFailed> failed = {best_failed};
      failed.insert(failed.end(), shape_failed.begin(), shape_failed.end());
      std::vector<ShapeFailed> others;
      for (const ShapeFailed& f : passed)
        if (f.right != best_failed.right || f.shift != best_failed.shift) others.push_back(f);
      pending.push_back({i, EL, std::move(failed), true, std::move(others)});
    }
  }
  // No right outline fits as it is, or the one that fits gives a top that cannot lie on the
  // desk: one side may lie on the wrong line in one view (a side face's edge next to a border
  // without a Hough line of its own); repairOneSide(), closest epipolar partners first. Not
  // for an outline inside a matched one (a cover part: repairing it would invent a book).
  const size_t matched = out.size();
  // The right partners to try for a pending outline: the closest on the epipolar lines first,
  // at most 6.
  auto closestFirst = [](std::vector<ShapeFailed> tries) {
    std::stable_sort(tries.begin(), tries.end(), [](const ShapeFailed& x, const ShapeFailed& y) {
      return x.epipolar_px < y.epipolar_px;
    });
    if (tries.size() > 6) tries.resize(6);
    return tries;
  };
  // A pair that fails the rectangle because both views' outlines are "top + side face" (the
  // top's border without contrast against its face, the face's bottom on the desk outlined
  // instead: two corners triangulate onto the desk, the other two above it): that side lifted
  // to the others' height in both views (liftSideFaces, on the corners' own evidence), when
  // the lifted pair is a top that lies on the desk (docs/paper-notes.md, twenty-first session).
  auto liftedPair = [&](size_t left, const Quad& il,
                        const std::vector<ShapeFailed>& failed) -> std::optional<StereoMatch> {
    const auto height = [&](const cv::Vec3d& X) { return desk->signedDistance(X); };
    StereoMatch best;
    for (const ShapeFailed& f : closestFirst(failed)) {
      Quad ir;
      for (int k = 0; k < 4; ++k) ir[k] = ER[f.right].corners[(k + f.shift) % 4];
      Corners3 P;
      bool front = true;
      for (int c = 0; c < 4 && front; ++c) {
        const camera::Triangulated t = camera::triangulate(calib.P_L, calib.P_R, il[c], ir[c]);
        front = t.in_front;
        P[c] = t.X;
      }
      if (!front) continue;
      int low_side = -1;
      const double low = o.min_height_above_desk_m;
      for (int k = 0; k < 4; ++k)
        if (std::abs(height(P[k])) < low && std::abs(height(P[(k + 1) % 4])) < low &&
            height(P[(k + 2) % 4]) > low && height(P[(k + 3) % 4]) > low)
          low_side = k;
      if (low_side < 0) continue;
      std::array<bool, 4> on_desk{};
      on_desk[static_cast<size_t>(low_side)] = true;
      const auto lifted =
          liftSideFaces(P, il, ir, lv, calib, *desk, o.side_faces, on_desk, low_side);
      if (!lifted) continue;
      const Quad dl = toQuad(calib.distortLeft(toVec(lifted->ideal_left)));
      const Quad dr = toQuad(calib.distortRight(toVec(lifted->ideal_right)));
      const auto book = stereo::reconstructBook(calib, F, lifted->ideal_left, lifted->ideal_right,
                                                grey_L, grey_R, dl, dr, o.stereo);
      if (book && offer(&best, left, f.right, *book, dr)) best.outline_left = dl;
    }
    if (best.left < 0) return std::nullopt;
    best.book.frame = objectFrame(best.book.corners_world);
    if (!physical(&best)) return std::nullopt;
    return best;
  };
  std::vector<StereoMatch> lifted_pairs;
  for (Pending& p : pending) {
    if (PL[p.left].candidate.side_face_side >= 0) continue;  // the lift below or nothing
    bool in_matched = false;
    for (size_t k = 0; k < matched && !in_matched; ++k) in_matched = inside(static_cast<int>(p.left), out[k].left);
    if (in_matched) continue;
    // The best repaired pair among `tries` (closest epipolar partners first, at most 6), when
    // it can lie on the desk.
    auto repaired = [&](const std::vector<ShapeFailed>& tries) -> std::optional<StereoMatch> {
      StereoMatch best;
      for (const ShapeFailed& f : closestFirst(tries)) {
        Quad ir;
        for (int k = 0; k < 4; ++k) ir[k] = ER[f.right].corners[(k + f.shift) % 4];
        const auto rep = repairOneSide(p.EL.corners, ir, lv, rv, calib, F, *desk, o,
                                       p.implausible ? o.repair_implausible_max_shift_px : o.repair_max_shift_px);
        if (!rep) continue;
        const Quad dl = toQuad(calib.distortLeft(toVec(rep->ideal_left)));
        const Quad dr = toQuad(calib.distortRight(toVec(rep->ideal_right)));
        const auto book = stereo::reconstructBook(calib, F, rep->ideal_left, rep->ideal_right, grey_L, grey_R, dl, dr, o.stereo);
        if (book && offer(&best, p.left, f.right, *book, dr))
          best.outline_left = rep->view == 0 ? std::optional<Quad>(dl) : std::nullopt;
      }
      if (best.left < 0) return std::nullopt;
      // A pair that lay implausibly is taken only where its repair leaves the top level: one
      // side on the wrong line is what the repair mends, and a top still tilted has another one.
      if (p.implausible && tiltDeg(best.book, *desk) > o.repair_implausible_max_tilt_deg)
        return std::nullopt;
      if (!physical(&best)) return std::nullopt;
      return best;
    };
    auto m = repaired(p.failed);
    // Where the best-correlating partner, repaired, still cannot lie on the desk, the others
    // that fit the outline may (repair_others).
    if (!m && repair_others && !p.others.empty()) m = repaired(p.others);
    if (m) {
      out.push_back(*m);
    } else if (o.lift_failed_pairs && !p.implausible) {
      if (auto l = liftedPair(p.left, p.EL.corners, p.failed)) lifted_pairs.push_back(*std::move(l));
    }
  }
  // (Not lifted again below.)
  out.insert(out.end(), lifted_pairs.begin(), lifted_pairs.end());
  // An outline with the corners of one side unbacked (features::FeatureOptions::
  // side_face_outlines) is a book only as "top + side face" lifted to its top.
  auto side_face_only = [&](const StereoMatch& m) { return PL[m.left].candidate.side_face_side >= 0; };
  if (!desk) {
    out.erase(std::remove_if(out.begin(), out.end(), side_face_only), out.end());
    return out;
  }
  // Only outermost outlines can be "top + side face": one inside another plausible book is part
  // of a cover (its sides on printed lines), and lifting it would invent a book. Outlines that
  // failed the stereo or desk checks (the desk's own border, a sheet) do not count as outer.
  for (StereoMatch& m : out) {
    bool in_other = false;
    for (const StereoMatch& n : out)
      if (&n != &m && inside(m.left, n.left)) {
        in_other = true;
        break;
      }
    if (in_other) continue;
    // A band of the cover's colour along a side first (the side moves out to a seen face
    // bottom), else "top + side face" (the side is lifted to the top's edge): when a side's own
    // face bottom is not seen, both hypotheses apply, and only the first has evidence of its
    // own (extendToSideFaces; scenes 1-100 248 / 52 -> 249 / 51 found / false, seeds 101-200
    // 241 / 57 -> 243 / 55, 60 lx 65 / 38 -> 65 / 37).
    std::optional<LiftedTop> lifted;
    const Corners3 top = sideFaceTop(m, calib, grey_L, grey_R, *desk, o.level_cover_spread_m);
    if (!side_face_only(m))
      lifted = extendToSideFaces(top, m.book.left, m.book.right, lv, calib, *desk, o.side_faces);
    if (!lifted) {
      lifted = liftSideFaces(top, m.book.left, m.book.right, lv, calib, *desk, o.side_faces,
                             sidesOnDesk(m.book, calib, F, *desk, o));
    }
    if (!lifted) continue;
    const Quad dl = toQuad(calib.distortLeft(toVec(lifted->ideal_left)));
    const Quad dr = toQuad(calib.distortRight(toVec(lifted->ideal_right)));
    if (auto book = stereo::reconstructBook(calib, F, lifted->ideal_left, lifted->ideal_right, grey_L, grey_R, dl, dr, o.stereo)) {
      m.book = *book;
      m.image_right = dr;
      m.outline_left = dl;
    }
  }
  // A "top + side face" outline that no right outline matches, or whose match was not lifted,
  // from the left view and the correlated height of its far half (liftLeftOutline). Not for one
  // inside another plausible book (a cover part), as above.
  if (o.lift_left_only) {
    const size_t n_out = out.size();
    LiftCache heights;
    for (size_t i = 0; i < PL.size(); ++i) {
      const int k = PL[i].candidate.side_face_side;
      if (k < 0) continue;
      bool skip = false;
      for (size_t j = 0; j < n_out && !skip; ++j)
        skip = (static_cast<size_t>(out[j].left) == i && out[j].outline_left) ||
               (!side_face_only(out[j]) && inside(static_cast<int>(i), out[j].left));
      if (skip) continue;
      const Quad il = toQuad(calib.undistortLeft(toVec(PL[i].corners)));
      const auto lifted = liftLeftOutline(il, k, grey_L, grey_R, lv, calib, *desk, o.min_height_above_desk_m,
                                          o.max_height_above_desk_m, o.side_faces,
                                          desk_source != DeskSource::kMarker, &heights);
      if (!lifted) continue;
      const Quad dl = toQuad(calib.distortLeft(toVec(lifted->ideal_left)));
      const Quad dr = toQuad(calib.distortRight(toVec(lifted->ideal_right)));
      const auto book = stereo::reconstructBook(calib, F, lifted->ideal_left, lifted->ideal_right, grey_L, grey_R, dl, dr, o.stereo);
      if (!book) continue;
      StereoMatch m;
      m.left = static_cast<int>(i);
      m.book = *book;
      m.image_right = dr;
      m.outline_left = dl;
      m.score = book->ncc;
      if (physical(&m)) out.push_back(m);
    }
  }
  // Lifted is what set outline_left here: these outlines skip the one-side repair above.
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](const StereoMatch& m) { return side_face_only(m) && !m.outline_left; }),
            out.end());
  return out;
}

}  // namespace rovis::pipeline
