#include "pipeline/book_selection.h"

#include <algorithm>
#include <array>
#include <numeric>

#include <opencv2/imgproc.hpp>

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

// The sides of a match's outline that lie on the desk in 3D rather than at its top's height:
// lower than (1 - side_line_drop) times the height of its corners (sideLineHeight, measured
// where a side crosses the epipolar lines by asin(side_line_min_sin) at least). F is the pair's
// fundamental matrix.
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

// The difference in height above `desk` between the match's highest and lowest corner.
double heightSpread(const StereoMatch& m, const stereo::Plane& desk) {
  double lo = desk.signedDistance(m.book.corners_world[0]), hi = lo;
  for (const cv::Vec3d& X : m.book.corners_world) {
    lo = std::min(lo, desk.signedDistance(X));
    hi = std::max(hi, desk.signedDistance(X));
  }
  return hi - lo;
}

// The top the side-face steps of matchOutlines reason about: the match's corners, or, when
// their heights above the desk lie more than `max_spread_m` apart (a flat top with a corner off
// in one view), its levelTop() where there is one.
Corners3 sideFaceTop(const StereoMatch& m, const camera::StereoCalibration& calib,
                     const cv::Mat& grey_L, const cv::Mat& grey_R, const stereo::Plane& desk,
                     double max_spread_m) {
  const Corners3& P = m.book.corners_world;
  if (heightSpread(m, desk) <= max_spread_m) return P;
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

std::optional<Corners3> levelTop(const StereoMatch& m, const camera::StereoCalibration& calib,
                                 const cv::Mat& grey_L, const cv::Mat& grey_R,
                                 const stereo::Plane& desk, int grid) {
  const Corners3& P = m.book.corners_world;
  double lo = desk.signedDistance(P[0]), hi = lo;
  for (const cv::Vec3d& X : P) {
    lo = std::min(lo, desk.signedDistance(X));
    hi = std::max(hi, desk.signedDistance(X));
  }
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
  double lowest = 1e9, highest = -1e9;
  for (const auto& X : book.corners_world) {
    const double h = desk.signedDistance(X);
    lowest = std::min(lowest, h);
    highest = std::max(highest, h);
  }
  if (lowest < o.min_height_above_desk_m || highest > o.max_height_above_desk_m) return false;
  // Books lie flat on the desk (paper Section III.D), and so do books lying on books.
  return tiltDeg(book, desk) <= o.max_tilt_deg;
}

std::vector<StereoMatch> matchOutlines(const ViewResult& lv, const ViewResult& rv,
                                       const cv::Mat& grey_L, const cv::Mat& grey_R,
                                       const camera::StereoCalibration& calib,
                                       const std::optional<stereo::Plane>& desk,
                                       const ChainOptions& o, DeskSource desk_source) {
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
    std::vector<ShapeFailed> shape_failed;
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
        if (desk && o.repair_max_shift_px > 0) shape_failed.push_back({ep, j, s});
        continue;
      }
      if (samples_L.empty()) samples_L = stereo::sampleQuad(grey_L, PL[i].corners, stereo::kCoverGrid);
      auto& sr = samples_R[j][static_cast<size_t>(s)];
      if (sr.empty()) sr = stereo::sampleQuad(grey_R, dr, stereo::kCoverGrid);
      book->ncc = stereo::sampledNcc(samples_L, sr);
      if (book->ncc < o.stereo.min_ncc) continue;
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
      pending.push_back({i, EL, std::move(failed), true});
    }
  }
  // No right outline fits as it is, or the one that fits gives a top that cannot lie on the
  // desk: one side may lie on the wrong line in one view (a side face's edge next to a border
  // without a Hough line of its own); repairOneSide(), closest epipolar partners first. Not
  // for an outline inside a matched one (a cover part: repairing it would invent a book).
  const size_t matched = out.size();
  for (Pending& p : pending) {
    if (PL[p.left].candidate.side_face_side >= 0) continue;  // the lift below or nothing
    bool in_matched = false;
    for (size_t k = 0; k < matched && !in_matched; ++k) in_matched = inside(static_cast<int>(p.left), out[k].left);
    if (in_matched) continue;
    std::stable_sort(p.failed.begin(), p.failed.end(),
                     [](const ShapeFailed& x, const ShapeFailed& y) { return x.epipolar_px < y.epipolar_px; });
    if (p.failed.size() > 6) p.failed.resize(6);
    StereoMatch best;
    for (const ShapeFailed& f : p.failed) {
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
    if (best.left < 0) continue;
    // A pair that lay implausibly is taken only where its repair leaves the top level: one side
    // on the wrong line is what the repair mends, and a top still tilted has another one.
    if (p.implausible && tiltDeg(best.book, *desk) > o.repair_implausible_max_tilt_deg) continue;
    if (physical(&best)) out.push_back(best);
  }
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

// `outer` is `inner` with one side moved outwards: two corners within 2 px of inner's, the other
// two on a side parallel (within 3 degrees) to inner's, and inner inside outer. Returns that
// side of inner (from corner i to i + 1), or -1.
int oneSideMovedOut(const Quad& inner, const Quad& outer) {
  int shift = 0;
  maxCornerDistance(inner, outer, &shift);  // the cyclic correspondence of the corners
  auto at = [&](int i) { return outer[(i + shift) % 4]; };
  int same = 0, moved = -1;
  for (int i = 0; i < 4; ++i) {
    if (cv::norm(inner[i] - at(i)) < 2.0) ++same;
    if (cv::norm(inner[i] - at(i)) >= 2.0 && cv::norm(inner[(i + 1) % 4] - at(i + 1)) >= 2.0) moved = i;
  }
  if (same != 2 || moved < 0) return -1;
  const cv::Point2d da = inner[(moved + 1) % 4] - inner[moved], db = at(moved + 1) - at(moved);
  const double sin_angle = std::abs(da.x * db.y - da.y * db.x) / (cv::norm(da) * cv::norm(db));
  return sin_angle < std::sin(3.0 * CV_PI / 180.0) && quadInside(inner, outer, 2.0) ? moved : -1;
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
  auto parallel = [](const cv::Point2d& da, const cv::Point2d& db) {
    return std::abs(da.x * db.y - da.y * db.x) / (cv::norm(da) * cv::norm(db)) < std::sin(3.0 * CV_PI / 180.0);
  };
  for (int k = 0; k < 4; ++k) {
    const int c0 = k, c1 = (k + 1) % 4, c2 = (k + 2) % 4, c3 = (k + 3) % 4;
    // c3 stays; c0 slides along inner's side c3 -> c0, c2 along side c2 -> c3; c1 moves out.
    if (!(cv::norm(inner[c3] - at(c3)) < 2.0)) continue;
    if (cv::norm(inner[c0] - at(c0)) < 2.0 || cv::norm(inner[c2] - at(c2)) < 2.0) continue;
    if (!(off(at(c0), inner[c3], inner[c0]) < 1.5 && off(at(c2), inner[c2], inner[c3]) < 1.5)) continue;
    if (!parallel(inner[c1] - inner[c0], at(c1) - at(c0)) || !parallel(inner[c2] - inner[c1], at(c2) - at(c1)))
      continue;
    if (quadInside(inner, outer, 2.0)) return k;
  }
  return -1;
}

namespace {

// Whether the camera at C sees the face below side k of the top `top` (world): C lies outside
// the vertical plane through that side, i.e. beyond it as seen from the top's centre.
bool sideFaceFacesCamera(const Corners3& top, int k, const cv::Vec3d& C) {
  const cv::Vec3d centre = 0.25 * (top[0] + top[1] + top[2] + top[3]);
  const cv::Vec3d up = (top[1] - top[0]).cross(top[3] - top[0]);
  cv::Vec3d out = (top[(k + 1) % 4] - top[k]).cross(up);
  if (out.dot(top[k] - centre) < 0) out = -out;
  return out.dot(C - top[k]) > 0;
}

}  // namespace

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
      if (desk && o.selection_level_grid > 0 && heightSpread(m[i], *desk) <= o.level_cover_spread_m)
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
      // A "top + side face" outline contains its top (its corners within side_face_match_px of
      // the predicted ones): without such an outline around a, nothing to compare.
      const Quad& qa = m[a].leftCorners(lv);
      bool around = false;
      for (size_t b = 0; b < n && !around; ++b)
        around = b != a && !dropped[b] && quadInside(qa, PL[m[b].left].corners, o.side_face_match_px + 1.0);
      if (!around) continue;
      // The outlines a's box predicts, from either top (computed when first needed).
      std::array<std::optional<std::vector<Quad>>, 2> outlines;
      std::array<std::vector<cv::Point2d>, 2> oc;
      for (size_t b = 0; b < n; ++b) {
        if (a == b || dropped[b]) continue;
        const bool level = onLevel(a, b);
        auto& out = outlines[level];
        if (!out) {
          out = sideFaceOutlines(topOf(a, level), qa, calib, *desk, o.side_faces);
          for (const Quad& q : *out) oc[level].push_back(cornerMean(q));
        }
        for (size_t k = 0; k < out->size(); ++k)
          if (cv::norm(centre[b] - oc[level][k]) < o.side_face_match_px &&
              maxCornerDistance(PL[m[b].left].corners, (*out)[k]) < o.side_face_match_px &&
              (sideEvidence(a, level) >= sideEvidence(b, level) + o.side_face_margin || onDeskSide(b)))
            dropped[b] = true;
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
  auto nests = [&](int a, int b) {  // b is a with a side moved out, by the rule above
    const Quad& qa = m[a].leftCorners(lv);
    const Quad& qb = m[b].leftCorners(lv);
    if (!(rank(a) - rank(b) <= o.nested_tie_fraction * std::abs(rank(a))) ||
        !(area(qa) > 0.8 * area(qb)))
      return false;
    const int side = oneSideMovedOut(qa, qb);  // cheap; the side-face evidence is not
    if (side < 0 ||
        sideEvidence(static_cast<size_t>(b), onLevel(static_cast<size_t>(a), static_cast<size_t>(b))) <
            sideEvidence(static_cast<size_t>(a), onLevel(static_cast<size_t>(a), static_cast<size_t>(b))) - 0.05)
      return false;
    // Beyond a side whose face the camera sees, the outer line can be that face's bottom
    // ("top + side face"; a book lying on a book shows it ending on the lower one, where the
    // desk-plane box model does not look): the side-face rules decide there.
    return !sideFaceFacesCamera(m[a].book.corners_world, side, camera_L);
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
