#include "features/book_candidates.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace rovis::features {

using segmentation::Line;

void FeatureOptions::check() const {
  auto bad = [](const char* m) { throw Error(ErrorCode::kBadArgument, m); };
  if (!(parallel_tol_deg >= 0 && parallel_tol_deg < 45)) bad("parallel tolerance must be in [0, 45) degrees");
  if (!(image_parallel_tol_deg >= 0 && image_parallel_tol_deg < 45) ||
      !(image_perpendicular_tol_deg >= 0 && image_perpendicular_tol_deg < 45))
    bad("image tolerances must be in [0, 45) degrees");
  if (!(perpendicular_tol_deg >= 0 && perpendicular_tol_deg < 45))
    bad("perpendicular tolerance must be in [0, 45) degrees");
  if (!(min_side_px > 0)) bad("minimum side length must be positive");
  if (!(support_tolerance_px >= 0)) bad("support tolerance must be >= 0");
  if (!(min_side_support >= 0 && min_side_support <= 1) || !(min_mean_support >= 0 && min_mean_support <= 1))
    bad("support fractions must be in [0, 1]");
  if (max_candidates < 1) bad("max_candidates must be at least 1");
  if (hidden_side_run_px < 1 || hidden_side_seen_px < 1 || hidden_side_min_seen_px < 1 ||
      !(hidden_side_reach_px > 0))
    bad("hidden-side lengths must be positive");
  if (!(min_visible_side >= 0 && min_visible_side <= 1) ||
      !(min_hidden_perimeter >= 0 && min_hidden_perimeter <= 1) ||
      !(min_hidden_area >= 0 && min_hidden_area <= 1) ||
      !(max_hidden_area >= 0 && max_hidden_area <= 1))
    bad("occlusion fractions must be in [0, 1]");
  if (!(corner_reach_px > 0) || min_backed_corners < 0 || min_backed_corners > 4)
    bad("corner reach must be positive and min_backed_corners in [0, 4]");
}

double Candidate::minSupport() const {
  return *std::min_element(side_support.begin(), side_support.end());
}
double Candidate::evidence() const {
  double e = 0;
  for (int k = 0; k < 4; ++k) e += cv::norm(corners[(k + 1) % 4] - corners[k]) * (2 * side_support[k] - 1);
  return e;
}

double Candidate::meanSupport() const {
  return (side_support[0] + side_support[1] + side_support[2] + side_support[3]) / 4.0;
}

namespace {

// Angle of a line's direction in [0, pi).
double lineAngle(const Line& l) {
  double a = l.theta + CV_PI / 2;
  if (a >= CV_PI) a -= CV_PI;
  return a;
}

// Direction angle in [0, pi) of an image line mapped to the desk plane: with x_img = H x_desk,
// the line l_img = (cos t, sin t, -rho) becomes l_desk = H^T l_img.
double deskAngle(const Line& l, const cv::Matx33d& H) {
  const cv::Vec3d ld = H.t() * cv::Vec3d(std::cos(l.theta), std::sin(l.theta), -l.rho);
  double a = std::atan2(ld[1], ld[0]) + CV_PI / 2;  // direction is normal + 90 degrees
  a = std::fmod(a, CV_PI);
  if (a < 0) a += CV_PI;
  return a;
}

double angleDiff(double a, double b) {  // undirected, in [0, pi/2]
  double d = std::abs(a - b);
  if (d > CV_PI / 2) d = CV_PI - d;
  return d;
}

struct ParallelPair {
  int a, b;
  double angle;  // mean direction angle in [0, pi)
};

}  // namespace

std::vector<Candidate> findCandidates(const segmentation::Segmentation& s, const FeatureOptions& o,
                                      bool* truncated, const Occluders* occluders,
                                      std::shared_ptr<const LineSupport> plain,
                                      std::shared_ptr<const LineSupport>* support_out) {
  o.check();
  if (truncated) *truncated = false;
  std::vector<Candidate> out;
  const bool occluded = occluders != nullptr;
  const cv::Mat hidden = occluded ? occluders->labels : cv::Mat();
  if (occluded && (hidden.type() != CV_8UC1 || hidden.size() != s.roi.rect.size() ||
                   occluders->outlines.size() > 8))
    throw Error(
        ErrorCode::kBadArgument,
        "occluder labels must be 8-bit, one channel, of the ROI's size, for at most 8 outlines");
  std::vector<Line> lines = s.lines;
  if (!plain || !plain->builtFor(s, o.support_tolerance_px, o.alignment_tol_deg))
    plain = std::make_shared<const LineSupport>(s, o.support_tolerance_px, o.alignment_tol_deg);
  if (support_out) *support_out = plain;
  std::optional<LineSupport> marked;  // with occluders, a copy to mark them in
  if (occluded) marked.emplace(*plain);
  const LineSupport& support = marked ? *marked : *plain;
  if (occluded) {
    marked->hide(hidden);  // before the hidden sides are looked for; add() extends it
    if (lines.size() >= 3) {
      const std::vector<Line> extra = hiddenSideLines(s, support, hidden, lines, o);
      lines.insert(lines.end(), extra.begin(), extra.end());
      marked->add(s, extra);
    }
  }
  const int n = static_cast<int>(lines.size());
  if (n < 4) return out;
  // With occluders, only outlines with a side line over one can run under it.
  std::vector<uint8_t> crosses(n, 0), touches(n, 0);
  if (occluded)
    for (int i = 0; i < n; ++i) crosses[i] = support.crosses(i), touches[i] = support.touches(i);
  std::vector<cv::Rect2d> occluder_bounds;
  if (occluded)
    for (const Quad& q : occluders->outlines) occluder_bounds.push_back(quadBounds(q));

  // Angles are compared on the desk plane when its homography is known (the paper's 12 degree
  // tolerances then hold for any viewing angle), in the image otherwise, where the perspective
  // skews a book's right angles and parallels (the image tolerances).
  const bool on_desk = s.roi.image_from_desk.has_value();
  const double par_tol = (on_desk ? o.parallel_tol_deg : o.image_parallel_tol_deg) * CV_PI / 180.0;
  const double perp_tol =
      (on_desk ? o.perpendicular_tol_deg : o.image_perpendicular_tol_deg) * CV_PI / 180.0;
  // cos and sin of every line once: intersections below are the inner loop.
  std::vector<double> cs(n), sn(n);
  for (int i = 0; i < n; ++i) cs[i] = std::cos(lines[i].theta), sn[i] = std::sin(lines[i].theta);
  auto meet = [&](int a, int b, cv::Point2d* p) {
    const double det = cs[a] * sn[b] - sn[a] * cs[b];
    if (std::abs(det) < 1e-9) return false;
    p->x = (lines[a].rho * sn[b] - lines[b].rho * sn[a]) / det;
    p->y = (lines[b].rho * cs[a] - lines[a].rho * cs[b]) / det;
    return true;
  };
  std::vector<double> ang(n);
  for (int i = 0; i < n; ++i)
    ang[i] = s.roi.image_from_desk ? deskAngle(lines[i], *s.roi.image_from_desk) : lineAngle(lines[i]);
  // Which line pairs are perpendicular within the tolerance (row-major n x n).
  std::vector<uint8_t> perpendicular(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      perpendicular[static_cast<size_t>(i) * n + j] =
          std::abs(angleDiff(ang[i], ang[j]) - CV_PI / 2) <= perp_tol;
  // A perfect digital edge (a 4-connected staircase, as Canny leaves it) fills
  // (1 + tan a) cos a / 2 of a 2 px wide band at angle a from the pixel axes: half of it
  // when axis-aligned, 0.71 at 45 degrees. Foreground counts are normalised to the
  // axis-aligned case with this weight per line, so that R_px does not depend on how a book
  // is turned.
  std::vector<double> fg_weight(n);
  for (int i = 0; i < n; ++i) {
    double a = std::fmod(lines[i].theta, CV_PI / 2);
    if (a > CV_PI / 4) a = CV_PI / 2 - a;
    fg_weight[i] = 0.5 / ((1 + std::tan(a)) * std::cos(a) / 2);
  }

  const cv::Point2d centre(s.roi.rect.x + s.roi.rect.width / 2.0,
                           s.roi.rect.y + s.roi.rect.height / 2.0);
  std::vector<ParallelPair> pairs;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (angleDiff(ang[i], ang[j]) >= par_tol) continue;
      // Too close to bound a book: separation measured where the lines pass the ROI centre.
      const double di = lines[i].distance(centre), dj = lines[j].distance(centre);
      const double sep = lines[i].normal().dot(lines[j].normal()) >= 0 ? di - dj : di + dj;
      if (std::abs(sep) < o.min_side_px) continue;
      double m = ang[i] + 0.5 * (ang[j] - ang[i]);
      if (std::abs(ang[j] - ang[i]) > CV_PI / 2) m += CV_PI / 2;  // wrap-around mean
      if (m >= CV_PI) m -= CV_PI;
      pairs.push_back({i, j, m});
    }

  const cv::Rect2d bounds(s.roi.rect.x - 0.5, s.roi.rect.y - 0.5, s.roi.rect.width,
                          s.roi.rect.height);
  auto inside = [&](const cv::Point2d& p) { return bounds.contains(p); };
  // Where every two lines meet, and whether inside the ROI: the four corners of an outline are
  // looked up, not intersected again for every pair of pairs.
  struct Corner {
    cv::Point2d p;
    bool ok = false;
  };
  std::vector<Corner> corners(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      Corner& c = corners[static_cast<size_t>(i) * n + j];
      c.ok = i != j && meet(i, j, &c.p) && inside(c.p);
    }
  auto corner = [&](int i, int j) -> const Corner& { return corners[static_cast<size_t>(i) * n + j]; };

  // Pairs sorted by direction: the perpendicular partners of a pair lie in one or two index
  // ranges (the direction interval wraps at pi), found by binary search.
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const ParallelPair& x, const ParallelPair& y) { return x.angle < y.angle; });
  std::vector<double> pair_angle(pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) pair_angle[k] = pairs[k].angle;
  // Whether line l's side between the two lines of pair p has the support a side needs, cached
  // (-1: not yet counted): a line belongs to about 2 |pairs| / n pairs, so the outlines that
  // share the side are many. Sides over occluders are counted by sides() only.
  std::vector<int8_t> side_ok(static_cast<size_t>(n) * pairs.size(), -1);
  auto side_backed = [&](int l, size_t p, const cv::Point2d& from, const cv::Point2d& to) {
    int8_t& ok = side_ok[static_cast<size_t>(l) * pairs.size() + p];
    if (ok < 0) {
      const SideCount sc = support.count(l, from, to);
      ok = static_cast<double>(sc.backed) / sc.samples >= o.min_side_support;
    }
    return ok != 0;
  };
  const uint8_t all_bits =
      occluded ? static_cast<uint8_t>((1u << occluders->outlines.size()) - 1) : 0;
  std::vector<size_t> partners;
  for (size_t u = 0; u < pairs.size(); ++u) {
    partners.clear();
    const double lo = pairs[u].angle + CV_PI / 2 - perp_tol, hi = pairs[u].angle + CV_PI / 2 + perp_tol;
    auto add_range = [&](double a, double b) {  // angles in [a, b], within [0, pi)
      const auto first = std::lower_bound(pair_angle.begin(), pair_angle.end(), a);
      const auto last = std::upper_bound(pair_angle.begin(), pair_angle.end(), b);
      for (auto it = first; it < last; ++it) {
        const size_t v = static_cast<size_t>(it - pair_angle.begin());
        if (v > u) partners.push_back(v);
      }
    };
    // The shifted intervals are disjoint (2 perp_tol < pi) and come in increasing order of angle,
    // so the partners are ascending and distinct.
    for (const double shift : {-CV_PI, 0.0, CV_PI}) add_range(std::max(0.0, lo + shift), std::min(CV_PI, hi + shift));
    for (const size_t v : partners) {
      const ParallelPair& P = pairs[u];
      const ParallelPair& Q = pairs[v];
      if (std::abs(angleDiff(P.angle, Q.angle) - CV_PI / 2) > perp_tol) continue;
      if (P.a == Q.a || P.a == Q.b || P.b == Q.a || P.b == Q.b) continue;
      // Every line pair must itself be perpendicular within the tolerance.
      const uint8_t* pa = &perpendicular[static_cast<size_t>(P.a) * n];
      const uint8_t* pb = &perpendicular[static_cast<size_t>(P.b) * n];
      if (!(pa[Q.a] && pa[Q.b] && pb[Q.a] && pb[Q.b])) continue;
      // Corners around the quad: a^c, a^d, b^d, b^c; sides on a, d, b, c.
      const Corner& c0 = corner(P.a, Q.a);
      const Corner& c1 = corner(P.a, Q.b);
      const Corner& c2 = corner(P.b, Q.b);
      const Corner& c3 = corner(P.b, Q.a);
      if (!(c0.ok && c1.ok && c2.ok && c3.ok)) continue;
      // Sides 0 and 2 lie on pair u's lines between pair v's, sides 1 and 3 the other way round.
      {
        const std::array<int, 4> l = {P.a, Q.b, P.b, Q.a};
        const std::array<const Corner*, 4> at = {&c0, &c1, &c2, &c3};
        bool backed = true;
        for (int k = 0; k < 4 && backed; ++k)
          if (!(crosses[l[k]] & all_bits))
            backed = side_backed(l[k], k % 2 == 0 ? v : u, at[k]->p, at[(k + 1) % 4]->p);
        if (!backed) continue;
      }
      // A book under an occluder has a border whose edges stop at it.
      if (occluded && !(touches[P.a] | touches[P.b] | touches[Q.a] | touches[Q.b])) continue;
      Quad q = {c0.p, c1.p, c2.p, c3.p};
      std::array<int, 4> side_line = {P.a, Q.b, P.b, Q.a};
      bool ok = true;
      for (int k = 0; k < 4 && ok; ++k) ok = cv::norm(q[(k + 1) % 4] - q[k]) >= o.min_side_px;
      if (!ok || !isConvex(q)) continue;
      Candidate c;
      double fg = 0, bg = 0;
      int seen_total = 0, hidden_total = 0;
      // Side support over what is seen, the samples under the occluders `bits` excused. As a
      // prefilter (every occluder excused), a side that is hidden whole passes.
      auto sides = [&](uint8_t bits, bool prefilter) {
        fg = bg = 0;
        seen_total = hidden_total = 0;
        for (int k = 0; k < 4; ++k) {
          SideCount sc;
          if (crosses[side_line[k]] & bits) {
            int h = 0;
            sc = support.countSeen(side_line[k], q[k], q[(k + 1) % 4], bits, &h);
            hidden_total += h;
            if (sc.samples == 0 && prefilter) {
              c.side_support[k] = 1.0;
              continue;
            }
            if (sc.samples == 0 || sc.samples < o.min_visible_side * (sc.samples + h)) return false;
          } else {
            sc = support.count(side_line[k], q[k], q[(k + 1) % 4]);
          }
          seen_total += sc.samples;
          c.side_support[k] = static_cast<double>(sc.backed) / sc.samples;
          if (c.side_support[k] < o.min_side_support) return false;
          const double f = sc.foreground * fg_weight[side_line[k]];
          fg += f;
          bg += std::max(0.0, sc.foreground + sc.background - f);
        }
        return c.meanSupport() >= o.min_mean_support;
      };
      if (!sides(all_bits, occluded)) continue;
      uint8_t bits = all_bits;  // the occluders in front of this outline
      if (occluded) {
        // Occluders inside the outline are parts of it; one whose top misses it hides nothing
        // of it that matters (its bit stays set, so that the side counts keep their fast path).
        const cv::Rect2d qb = quadBounds(q);
        bool near = false;
        for (size_t j = 0; j < occluders->outlines.size(); ++j) {
          const cv::Rect2d& ob = occluder_bounds[j];
          if ((ob & qb).area() <= 0) continue;
          const double tol = occluders->partTolerance(j);
          const bool maybe_inside = ob.x >= qb.x - tol && ob.y >= qb.y - tol &&
                                    ob.br().x <= qb.br().x + tol && ob.br().y <= qb.br().y + tol;
          if (maybe_inside && quadInside(occluders->outlines[j], q, tol))
            bits &= static_cast<uint8_t>(~(1u << j));
          else
            near = true;
        }
        if (!near || !((crosses[P.a] | crosses[P.b] | crosses[Q.a] | crosses[Q.b]) & bits))
          continue;
        if (!sides(bits, false)) continue;
        c.hidden_perimeter =
            static_cast<double>(hidden_total) / std::max(1, seen_total + hidden_total);
        if (c.hidden_perimeter < o.min_hidden_perimeter) continue;
      }
      // Corner k joins side k-1 (ending at q[k]) and side k (starting at q[k]).
      int corners_ok = 0;
      std::array<bool, 4> backed_corner{};
      for (int k = 0; k < 4; ++k) {
        const int prev = (k + 3) % 4;
        const cv::Point2d& at = q[k];
        const cv::Point2d next_dir = q[(k + 1) % 4] - at, prev_dir = q[prev] - at;
        const double rn = std::min(o.corner_reach_px, 0.2 * cv::norm(next_dir));
        const double rp = std::min(o.corner_reach_px, 0.2 * cv::norm(prev_dir));
        // Under occluders, over the seen samples next to the corner (at least a few of them).
        auto reach = [&](int line, const cv::Point2d& to) {
          if (!(crosses[line] & bits)) return support.count(line, at, to);
          SideCount c = support.countSeen(line, at, to, bits, nullptr);
          if (c.samples < 3) c.backed = 0, c.samples = std::max(c.samples, 1);
          return c;
        };
        const SideCount a = reach(side_line[k], at + next_dir * (rn / cv::norm(next_dir)));
        const SideCount b = reach(side_line[prev], at + prev_dir * (rp / cv::norm(prev_dir)));
        if (2 * a.backed >= a.samples && 2 * b.backed >= b.samples) {
          ++corners_ok;
          backed_corner[k] = true;
        } else if (occluded) {
          cv::Point px(cvRound(at.x) - s.roi.rect.x, cvRound(at.y) - s.roi.rect.y);
          if (px.inside(cv::Rect({}, hidden.size())) && (hidden.at<uchar>(px) & bits)) ++corners_ok;
        }
      }
      int side_face = -1;  // side k joins corners k and k + 1
      if (corners_ok < o.min_backed_corners && o.side_face_outlines && !occluded && corners_ok == 2)
        for (int k = 0; k < 4; ++k)
          if (!backed_corner[k] && !backed_corner[(k + 1) % 4] &&
              c.side_support[k] >= o.side_face_min_support &&
              c.side_support[(k + 1) % 4] >= o.side_face_min_support &&
              c.side_support[(k + 3) % 4] >= o.side_face_min_support)
            side_face = k;
      if (corners_ok < o.min_backed_corners && side_face < 0) continue;
      if (occluded) {
        // Share of the area under the occluders' tops (their side faces are only estimated),
        // sampled on a 16 x 16 grid of the quad's bilinear parametrisation (a few per cent is
        // all the tests need).
        int under = 0;
        for (int u = 0; u < 16; ++u)
          for (int w = 0; w < 16; ++w) {
            const cv::Point2d p = bilinearPoint(q, (u + 0.5) / 16, (w + 0.5) / 16);
            for (size_t j = 0; j < occluders->outlines.size(); ++j)
              if ((bits >> j & 1u) && insideQuad(occluders->outlines[j], p)) {
                ++under;
                break;
              }
          }
        c.hidden_area = under / 256.0;
        if (c.hidden_area < o.min_hidden_area || c.hidden_area > o.max_hidden_area) continue;
      }
      // Make the quad clockwise on screen, then start at the top-left corner.
      if (signedArea(q) < 0) {
        std::reverse(q.begin(), q.end());
        // Side k joined q[k] and q[k+1]; after the reversal it joins old q[3-k] and q[2-k],
        // which was old side 2-k.
        const std::array<int, 4> l = side_line;
        const std::array<double, 4> sup = c.side_support;
        for (int k = 0; k < 4; ++k) {
          side_line[k] = l[(6 - k) % 4];
          c.side_support[k] = sup[(6 - k) % 4];
        }
        if (side_face >= 0) side_face = (6 - side_face) % 4;
      }
      const int shift = topLeftShift(q);
      for (int k = 0; k < 4; ++k) {
        c.corners[k] = q[(k + shift) % 4];
        c.lines[k] = side_line[(k + shift) % 4];
      }
      const std::array<double, 4> sup = c.side_support;
      for (int k = 0; k < 4; ++k) c.side_support[k] = sup[(k + shift) % 4];
      if (side_face >= 0) c.side_face_side = (side_face - shift + 4) % 4;
      c.foreground_px = static_cast<int>(std::lround(fg));
      c.background_px = static_cast<int>(std::lround(bg));
      c.area_px = area(c.corners);
      out.push_back(c);
      if (static_cast<int>(out.size()) >= o.max_candidates) {
        if (truncated) *truncated = true;
        goto done;
      }
    }
  }
done:
  std::stable_sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    if ((a.side_face_side >= 0) != (b.side_face_side >= 0)) return b.side_face_side >= 0;
    if (a.meanSupport() != b.meanSupport()) return a.meanSupport() > b.meanSupport();
    return a.area_px > b.area_px;
  });
  return out;
}

}  // namespace rovis::features
