#include "pipeline/side_faces.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/sampling.h"
#include "stereo/cover_plane.h"

namespace rovis::pipeline {
namespace {

// Samples along a-b (inner 80 %, 1 px apart) with a gradient across the segment of at least
// min_gradient within +-search px of it; `total` receives the number of samples.
int backedSamples(const cv::Mat& img, const cv::Point& off, cv::Point2d a, cv::Point2d b,
                  const SideFaceOptions& so, int* total, double min_len = 10, double stride = 1.0) {
  a -= cv::Point2d(off);
  b -= cv::Point2d(off);
  *total = 0;
  const double len = cv::norm(b - a);
  if (len < min_len) return 0;
  const cv::Point2d d = (b - a) / len, n(-d.y, d.x);
  int backed = 0;
  for (double t = 0.1 * len; t <= 0.9 * len; t += stride) {
    const cv::Point2d p = a + d * t;
    ++*total;
    // Backed when the central difference over 2 px reaches 2 min_gradient at any offset within
    // +-search_px (0.5 px apart, and +-search_px itself); tried from the prediction outwards, the
    // first that reaches it decides.
    const int steps = static_cast<int>(std::ceil(so.search_px / 0.5 - 1e-9));
    for (int k = 0; k <= 2 * steps; ++k) {
      const double o = (k % 2 ? 1 : -1) * std::min(so.search_px, 0.5 * ((k + 1) / 2));
      const cv::Point2d q = p + n * o;
      const double g = maxChannelDifference(img, q + n, q - n);
      if (std::isfinite(g) && std::abs(g) >= 2 * so.min_gradient) {
        ++backed;
        break;
      }
    }
  }
  return backed;
}

}  // namespace

bool sideVisible(const Corners3& P, int k, const cv::Vec3d& camera, const stereo::Plane& desk) {
  const cv::Vec3d centre = (P[0] + P[1] + P[2] + P[3]) * 0.25;
  const cv::Vec3d mid = (P[k] + P[(k + 1) % 4]) * 0.5;
  // The face's outward normal: across the side within the desk plane (mid - centre alone turns
  // with corners that are not a rectangle's, such as "top + side" phantom corners).
  cv::Vec3d along = P[(k + 1) % 4] - P[k];
  along -= desk.n * along.dot(desk.n);
  cv::Vec3d out = mid - centre;
  out -= desk.n * out.dot(desk.n);
  const double len2 = along.dot(along);
  if (len2 > 0) out -= along * (out.dot(along) / len2);
  return out.dot(camera - mid) > 0;
}

// Evidence for the bottom edge of side face k of the box with top P (backed, total samples);
// total = 0 when the face looks away or is too thin in the image to judge.
std::pair<int, int> sideBottom(const Corners3& P, int k, const ViewResult& lv,
                               const camera::StereoCalibration& calib, const stereo::Plane& desk,
                               const SideFaceOptions& so, double stride = 1.0) {
  if (!sideVisible(P, k, camera::StereoCalibration::cameraCentre(calib.P_L), desk)) return {0, 0};
  // A corner's height is the weak part of its triangulation (it slides along the left ray); the
  // top is flat, so each corner is put on the top's mean plane along its left ray.
  const double h = stereo::meanHeight(desk, P);
  const cv::Point2d pa = camera::StereoCalibration::project(calib.P_L, P[k]);
  const cv::Point2d pb = camera::StereoCalibration::project(calib.P_L, P[(k + 1) % 4]);
  const stereo::Plane top{desk.n, desk.d + h};
  const auto a = stereo::backProject(calib.P_L, pa, top);
  const auto b = stereo::backProject(calib.P_L, pb, top);
  if (!a || !b) return {0, 0};
  const auto px = calib.distortLeft({pa, pb, camera::StereoCalibration::project(calib.P_L, *a - desk.n * h),
                                     camera::StereoCalibration::project(calib.P_L, *b - desk.n * h)});
  const double band = std::min(cv::norm(px[2] - px[0]), cv::norm(px[3] - px[1]));
  if (band < so.min_band_px) return {0, 0};
  // The height is known to a few per cent: the search grows with the band.
  SideFaceOptions wide = so;
  wide.search_px = std::max(so.search_px, so.search_fraction * band);
  int t = 0;
  const int backed = backedSamples(lv.segmentation.smoothed, lv.roi.rect.tl(), px[2], px[3], wide, &t, 10, stride);
  return {backed, t};
}

std::optional<double> faceBottomEvidence(const Corners3& top, int k, const ViewResult& lv,
                                         const camera::StereoCalibration& calib,
                                         const stereo::Plane& desk, const SideFaceOptions& so) {
  const auto [backed, total] = sideBottom(top, k, lv, calib, desk, so);
  if (total == 0) return std::nullopt;
  return static_cast<double>(backed) / total;
}

std::optional<double> sideLineHeight(const Quad& il, const Quad& ir, int k,
                                     const camera::StereoCalibration& calib, const cv::Matx33d& F,
                                     const stereo::Plane& desk, double min_sin) {
  const cv::Point2d a = il[k], b = il[(k + 1) % 4], c = ir[k], d = ir[(k + 1) % 4];
  if (!(cv::norm(b - a) > 1 && cv::norm(d - c) > 1)) return std::nullopt;
  const cv::Point2d m = (a + b) * 0.5;
  // The epipolar line of the midpoint in the right view, against the right side's direction.
  const cv::Vec3d e = F * cv::Vec3d(m.x, m.y, 1);
  const cv::Point2d ed(-e[1], e[0]), sd = d - c;
  const double en = cv::norm(ed);
  if (!(en > 0)) return std::nullopt;
  if (std::abs(ed.x * sd.y - ed.y * sd.x) / (en * cv::norm(sd)) < min_sin) return std::nullopt;
  const cv::Vec3d l = lineThrough(c, d);
  const cv::Matx41d plane = calib.P_R.t() * cv::Matx31d(l[0], l[1], l[2]);
  const cv::Vec3d C = camera::StereoCalibration::cameraCentre(calib.P_L);
  const cv::Matx33d M = calib.P_L.get_minor<3, 3>(0, 0);
  const cv::Vec3d D = M.inv() * cv::Vec3d(m.x, m.y, 1);
  const double f1 = plane(0) * D[0] + plane(1) * D[1] + plane(2) * D[2];
  const double f0 = plane(0) * C[0] + plane(1) * C[1] + plane(2) * C[2] + plane(3);
  if (!(std::abs(f1) > 1e-12 * (std::abs(f0) + 1))) return std::nullopt;
  return desk.signedDistance(C - D * (f0 / f1));
}

double sideFaceEvidence(const Corners3& P, const ViewResult& lv,
                        const camera::StereoCalibration& calib, const stereo::Plane& desk,
                        const SideFaceOptions& so) {
  int backed = 0, total = 0;
  for (int k = 0; k < 4; ++k) {
    const auto [b, t] = sideBottom(P, k, lv, calib, desk, so);
    backed += b;
    total += t;
  }
  return total > 0 ? static_cast<double>(backed) / total : 1.0;
}

std::vector<Quad> sideFaceOutlines(const Corners3& P, const Quad& q,
                                   const camera::StereoCalibration& calib,
                                   const stereo::Plane& desk, const SideFaceOptions& so) {
  const cv::Vec3d centre = (P[0] + P[1] + P[2] + P[3]) * 0.25;
  const cv::Vec3d C = camera::StereoCalibration::cameraCentre(calib.P_L);
  // Image line of each side as seen on the top, and of its bottom edge on the desk if visible.
  std::array<cv::Vec3d, 4> top_line, bottom_line;
  std::array<bool, 4> visible{};
  for (int k = 0; k < 4; ++k) {
    top_line[k] = lineThrough(q[k], q[(k + 1) % 4]);
    const cv::Vec3d& a = P[k];
    const cv::Vec3d& b = P[(k + 1) % 4];
    const cv::Vec3d mid = (a + b) * 0.5;
    cv::Vec3d out = mid - centre;
    out -= desk.n * out.dot(desk.n);
    if (out.dot(C - mid) <= 0) continue;
    const auto px = calib.distortLeft(
        {camera::StereoCalibration::project(calib.P_L, a - desk.n * desk.signedDistance(a)),
         camera::StereoCalibration::project(calib.P_L, b - desk.n * desk.signedDistance(b))});
    if (std::min(cv::norm(px[0] - q[k]), cv::norm(px[1] - q[(k + 1) % 4])) < so.min_band_px) continue;
    bottom_line[k] = lineThrough(px[0], px[1]);
    visible[k] = true;
  }
  std::vector<Quad> out;
  // Corner k joins side k-1 and side k.
  auto build = [&](const std::array<bool, 4>& dropped) {
    Quad r;
    for (int k = 0; k < 4; ++k) {
      const int prev = (k + 3) % 4;
      const cv::Vec3d& l1 = dropped[prev] ? bottom_line[prev] : top_line[prev];
      const cv::Vec3d& l2 = dropped[k] ? bottom_line[k] : top_line[k];
      if (!meetLines(l1, l2, &r[k])) return;
    }
    out.push_back(r);
  };
  for (int k = 0; k < 4; ++k) {
    if (!visible[k]) continue;
    std::array<bool, 4> d{};
    d[k] = true;
    build(d);
    if (visible[(k + 1) % 4]) {
      d[(k + 1) % 4] = true;
      build(d);
    }
  }
  return out;
}

namespace {

// Hypothesis "side k of the outline whose top is P (world) is a side face's bottom", with the
// top's near edge lifted to `lifted_left` (ideal left pixels) at height h: the box's vertical
// edges at the lifted corners run down to the desk, and nothing lies on the desk below side k.
bool liftBacked(const Corners3& P, int k, const Quad& lifted_left, double h, const ViewResult& lv,
                const camera::StereoCalibration& calib, const stereo::Plane& desk,
                const SideFaceOptions& so) {
  int vb = 0, vt = 0;
  for (int e : {k, (k + 1) % 4}) {
    const auto X = stereo::backProject(calib.P_L, lifted_left[e], stereo::Plane{desk.n, desk.d + h});
    if (!X) continue;
    const cv::Point2d foot = camera::StereoCalibration::project(calib.P_L, *X - desk.n * h);
    const auto px = calib.distortLeft({lifted_left[e], foot});
    int t = 0;
    vb += backedSamples(lv.segmentation.smoothed, lv.roi.rect.tl(), px[0], px[1], so, &t,
                        so.min_vertical_px);
    vt += t;
  }
  if (vt == 0 || static_cast<double>(vb) / vt < so.min_lift_evidence) return false;
  const auto [bb, bt] = sideBottom(P, k, lv, calib, desk, so);
  return !(bt > 0 && static_cast<double>(bb) / bt > so.max_below_evidence);
}

}  // namespace

std::optional<LiftedTop> liftSideFaces(const Corners3& P, const Quad& ideal_left,
                                       const Quad& ideal_right, const ViewResult& lv,
                                       const camera::StereoCalibration& calib,
                                       const stereo::Plane& desk, const SideFaceOptions& so,
                                       const std::array<bool, 4>& on_desk, int only_side) {
  const cv::Vec3d C_L = camera::StereoCalibration::cameraCentre(calib.P_L);
  std::array<Quad, 2> q = {ideal_left, ideal_right};
  const std::array<const cv::Matx34d*, 2> Ps = {&calib.P_L, &calib.P_R};
  bool changed = false;
  for (int k = 0; k < 4; ++k) {
    if ((only_side >= 0 && k != only_side) || !sideVisible(P, k, C_L, desk)) continue;
    // Height of the top from the opposite side, whose corners are real top corners either way.
    const double h = 0.5 * (desk.signedDistance(P[(k + 2) % 4]) + desk.signedDistance(P[(k + 3) % 4]));
    std::array<Quad, 2> moved = q;
    bool ok = true;
    for (int v = 0; v < 2 && ok; ++v) {
      const auto b0 = stereo::backProject(*Ps[v], q[v][k], desk);
      const auto b1 = stereo::backProject(*Ps[v], q[v][(k + 1) % 4], desk);
      if (!b0 || !b1) {
        ok = false;
        break;
      }
      const cv::Point2d t0 = camera::StereoCalibration::project(*Ps[v], *b0 + desk.n * h);
      const cv::Point2d t1 = camera::StereoCalibration::project(*Ps[v], *b1 + desk.n * h);
      ok = replaceSide(q[v], k, lineThrough(t0, t1), &moved[v]);
      if (ok && std::min(cv::norm(moved[v][k] - q[v][k]), cv::norm(moved[v][(k + 1) % 4] - q[v][(k + 1) % 4])) < so.min_band_px)
        ok = false;
    }
    if (!ok) continue;
    if (!on_desk[static_cast<size_t>(k)] && !liftBacked(P, k, moved[0], h, lv, calib, desk, so)) continue;
    q = moved;
    changed = true;
  }
  if (!changed) return std::nullopt;
  return LiftedTop{q[0], q[1]};
}

std::optional<LiftedTop> extendToSideFaces(const Corners3& P, const Quad& ideal_left,
                                           const Quad& ideal_right, const ViewResult& lv,
                                           const camera::StereoCalibration& calib,
                                           const stereo::Plane& desk, const SideFaceOptions& so) {
  const cv::Vec3d C_L = camera::StereoCalibration::cameraCentre(calib.P_L);
  const double h = stereo::meanHeight(desk, P);
  const stereo::Plane top{desk.n, desk.d + h};
  // The top's corners on its mean plane along the left rays (as sideBottom puts them).
  Corners3 A;
  for (int i = 0; i < 4; ++i) {
    const auto X = stereo::backProject(calib.P_L, ideal_left[i], top);
    if (!X) return std::nullopt;
    A[i] = *X;
  }
  const cv::Vec3d centre = (A[0] + A[1] + A[2] + A[3]) * 0.25;
  std::array<Quad, 2> q = {ideal_left, ideal_right};
  const std::array<const cv::Matx34d*, 2> Ps = {&calib.P_L, &calib.P_R};
  bool changed = false;
  for (int k = 0; k < 4; ++k) {
    if (!sideVisible(A, k, C_L, desk)) continue;
    const auto [b0, t0] = sideBottom(A, k, lv, calib, desk, so);
    if (t0 == 0 || b0 > so.max_below_evidence * t0) continue;  // a face bottom is there: a border
    const int k1 = (k + 1) % 4;
    cv::Vec3d along = A[k1] - A[k];
    along -= desk.n * along.dot(desk.n);
    cv::Vec3d u = (A[k] + A[k1]) * 0.5 - centre;
    u -= desk.n * u.dot(desk.n);
    if (along.dot(along) > 0) u -= along * (u.dot(along) / along.dot(along));
    const double un = cv::norm(u);
    if (!(un > 0)) continue;
    u *= 1.0 / un;
    // A band is narrower than half the book across it.
    const double reach = std::min(so.max_extend_m, un);
    std::vector<double> deltas, evidence;
    for (double delta = 2 * so.extend_step_m; delta <= reach + 1e-12; delta += so.extend_step_m) {
      Corners3 B = A;
      B[k] += u * delta;
      B[k1] += u * delta;
      const auto [b, t] = sideBottom(B, k, lv, calib, desk, so, 3.0);  // every third sample
      deltas.push_back(delta);
      evidence.push_back(t > 0 ? static_cast<double>(b) / t : 0.0);
    }
    if (evidence.empty()) continue;
    // The search around each predicted bottom makes a plateau of offsets that all see the edge:
    // its middle is where the edge is.
    const size_t first = static_cast<size_t>(std::max_element(evidence.begin(), evidence.end()) - evidence.begin());
    const double best = evidence[first];
    size_t last = first;
    while (last + 1 < evidence.size() && evidence[last + 1] >= best - 0.02) ++last;
    const double best_delta = 0.5 * (deltas[first] + deltas[last]);
    if (best < so.min_extend_evidence) continue;
    {  // the chosen offset with every sample
      Corners3 B = A;
      B[k] += u * best_delta;
      B[k1] += u * best_delta;
      const auto [b, t] = sideBottom(B, k, lv, calib, desk, so);
      if (t == 0 || b < so.min_extend_evidence * t) continue;
    }
    // The lateral sides run on along the band (the cover's edges there have contrast).
    const cv::Vec3d nk = A[k] + u * best_delta, nk1 = A[k1] + u * best_delta;
    const auto px = calib.distortLeft({camera::StereoCalibration::project(calib.P_L, A[k]),
                                       camera::StereoCalibration::project(calib.P_L, nk),
                                       camera::StereoCalibration::project(calib.P_L, A[k1]),
                                       camera::StereoCalibration::project(calib.P_L, nk1)});
    int lb = 0, lt = 0;
    for (int e = 0; e < 2; ++e) {
      int t = 0;
      lb += backedSamples(lv.segmentation.smoothed, lv.roi.rect.tl(), px[2 * e], px[2 * e + 1], so, &t, 5);
      lt += t;
    }
    if (lt == 0 || lb < so.min_lateral_evidence * lt) continue;
    std::array<Quad, 2> moved = q;
    bool ok = true;
    for (int v = 0; v < 2 && ok; ++v)
      ok = replaceSide(q[v], k, lineThrough(camera::StereoCalibration::project(*Ps[v], nk),
                                            camera::StereoCalibration::project(*Ps[v], nk1)),
                       &moved[v]);
    if (!ok) continue;
    q = moved;
    changed = true;
  }
  if (!changed) return std::nullopt;
  return LiftedTop{q[0], q[1]};
}

namespace {

// levelCoverHeight over a wide range: scanned in 6 mm steps on a 12 x 12 grid first (the
// correlation's peak is about a pixel of disparity wide, a centimetre at the desk), then in its
// default steps and grid within 8 mm of the best. A quad within 1.5 px of one met before
// (`seen`) takes its height: the many variants of one outline share their far halves and sides.
std::optional<double> levelHeight(const camera::StereoCalibration& calib, const cv::Mat& grey_L,
                                  const cv::Mat& grey_R, const Quad& q, const stereo::Plane& desk,
                                  double lo_m, double hi_m,
                                  std::vector<std::pair<Quad, std::optional<double>>>* seen) {
  if (seen)
    for (const auto& [p, h] : *seen)
      if (maxCornerDistance(p, q) < 1.5) return h;
  stereo::LevelCoverOptions coarse;
  coarse.step_m = 0.006;
  coarse.grid = 12;
  std::optional<double> h = stereo::levelCoverHeight(calib, grey_L, grey_R, q, desk, lo_m, hi_m, coarse);
  if (h)
    h = stereo::levelCoverHeight(calib, grey_L, grey_R, q, desk, std::max(lo_m, *h - 0.008),
                                 std::min(hi_m, *h + 0.008));
  if (seen) seen->emplace_back(q, h);
  return h;
}

}  // namespace

std::optional<LiftedTop> liftLeftOutline(const Quad& il, int k, const cv::Mat& grey_L,
                                         const cv::Mat& grey_R, const ViewResult& lv,
                                         const camera::StereoCalibration& calib,
                                         const stereo::Plane& desk, double lo_m, double hi_m,
                                         const SideFaceOptions& so, bool measure_support,
                                         LiftCache* cache) {
  if (k < 0 || k > 3) return std::nullopt;
  const int k1 = (k + 1) % 4, k2 = (k + 2) % 4, k3 = (k + 3) % 4;
  // The half of the outline away from side k lies on the top whatever the face's height (a book
  // is far less thick than it is deep).
  Quad far = il;
  far[k] = 0.5 * (il[k] + il[k3]);
  far[k1] = 0.5 * (il[k1] + il[k2]);
  const auto top_h = levelHeight(calib, grey_L, grey_R, far, desk, lo_m, hi_m, cache ? &cache->tops : nullptr);
  if (!top_h) return std::nullopt;
  // What the face stands on, just beyond side k, measured in the same way where the desk plane
  // may be off there (a desk measured in stereo: 2 degrees off with a wide lens). Not where the
  // marker gives the plane to a millimetre: a strip of desk measures a few millimetres off, and
  // tens where its grain runs along the epipolar lines. A strip of about a tenth of the
  // outline's depth, from 2 px beyond the side; where it has nothing to correlate (a plain
  // desk), the desk plane stands.
  std::optional<double> ground;
  if (measure_support) {
    const cv::Point2d centre = 0.25 * (il[0] + il[1] + il[2] + il[3]);
    cv::Point2d along = il[k1] - il[k];
    const double side_len = cv::norm(along);
    if (!(side_len > 0)) return std::nullopt;
    along *= 1.0 / side_len;
    cv::Point2d outward(-along.y, along.x);
    if (outward.dot(0.5 * (il[k] + il[k1]) - centre) < 0) outward = -outward;
    const double depth = 0.5 * (cv::norm(il[k2] - il[k1]) + cv::norm(il[k] - il[k3]));
    const double w = std::max(8.0, 0.1 * depth);
    const Quad strip = {il[k] + 2.0 * outward, il[k1] + 2.0 * outward, il[k1] + (2.0 + w) * outward,
                        il[k] + (2.0 + w) * outward};
    ground = levelHeight(calib, grey_L, grey_R, strip, desk, -0.03, std::max(-0.03, *top_h - lo_m),
                         cache ? &cache->grounds : nullptr);
  }
  stereo::Plane support = desk;
  if (ground) support.d += *ground;
  const double h = *top_h - (ground ? *ground : 0.0);
  if (!(h >= lo_m)) return std::nullopt;
  const stereo::Plane top{desk.n, desk.d + *top_h};
  Corners3 P;
  for (int i = 0; i < 4; ++i) {
    const auto X = stereo::backProject(calib.P_L, il[i], top);
    if (!X) return std::nullopt;
    P[i] = *X;
  }
  if (!sideVisible(P, k, camera::StereoCalibration::cameraCentre(calib.P_L), support)) return std::nullopt;
  // Side k's image line put on the surface beyond and lifted by the face's height.
  const auto b0 = stereo::backProject(calib.P_L, il[k], support);
  const auto b1 = stereo::backProject(calib.P_L, il[k1], support);
  if (!b0 || !b1) return std::nullopt;
  Quad moved;
  if (!replaceSide(il, k, lineThrough(camera::StereoCalibration::project(calib.P_L, *b0 + desk.n * h),
                                      camera::StereoCalibration::project(calib.P_L, *b1 + desk.n * h)),
                   &moved))
    return std::nullopt;
  if (std::min(cv::norm(moved[k] - il[k]), cv::norm(moved[k1] - il[k1])) < so.min_band_px) return std::nullopt;
  if (!quadInside(moved, il, 1.0)) return std::nullopt;
  if (!liftBacked(P, k, moved, h, lv, calib, support, so)) return std::nullopt;
  // The right view's quad: the lifted top, on its plane along the left rays, projected.
  LiftedTop out{moved, {}};
  for (int i = 0; i < 4; ++i) {
    const auto X = stereo::backProject(calib.P_L, moved[i], top);
    if (!X) return std::nullopt;
    out.ideal_right[i] = camera::StereoCalibration::project(calib.P_R, *X);
  }
  return out;
}

}  // namespace rovis::pipeline
