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

LineSupport::LineSupport(const segmentation::Segmentation& s, double tolerance_px,
                         double alignment_tol_deg)
    : LineSupport(s, s.lines, tolerance_px, alignment_tol_deg) {}

LineSupport::LineSupport(const segmentation::Segmentation& s, const std::vector<Line>& lines,
                         double tolerance_px, double alignment_tol_deg)
    : rect_(s.roi.rect), tolerance_px_(tolerance_px), alignment_tol_deg_(alignment_tol_deg) {
  add(s, lines);
}

void LineSupport::add(const segmentation::Segmentation& s, const std::vector<Line>& more) {
  const double tolerance_px = tolerance_px_;
  const double cos_tol = std::cos(alignment_tol_deg_ * CV_PI / 180.0);
  const int reach = static_cast<int>(std::ceil(tolerance_px)) + 1;
  const cv::Rect rect = s.roi.rect;
  const cv::Mat& edges = s.edges;
  const size_t first_new = lines_.size();
  lines_.insert(lines_.end(), more.begin(), more.end());
  profiles_.resize(lines_.size());
  for (size_t i = first_new; i < lines_.size(); ++i) {
    const Line& l = lines_[i];
    const double c = std::cos(l.theta), sn = std::sin(l.theta);
    Profile& p = profiles_[i];
    // Walk the major axis of the line (rows for steep lines, columns otherwise), one sample per
    // row or column of the ROI.
    p.steep = std::abs(sn) < std::abs(c);
    p.c = c;
    p.s = sn;
    p.first = p.steep ? rect.y : rect.x;
    const int n = p.steep ? rect.height : rect.width;
    p.backed.assign(n + 1, 0);
    p.fg.assign(n + 1, 0);
    p.bg.assign(n + 1, 0);
    for (int k = 0; k < n; ++k) {
      const int major = p.first + k;
      const double minor = p.steep ? (l.rho - major * sn) / c : (l.rho - major * c) / sn;
      const int mi = cvRound(minor);
      int on = 0, f = 0, b = 0;
      auto at = [&](const cv::Mat& m, int mn) -> int {
        const int x = (p.steep ? mn : major) - rect.x, y = (p.steep ? major : mn) - rect.y;
        if (x < 0 || y < 0 || x >= rect.width || y >= rect.height) return -1;
        return m.at<uchar>(y, x) != 0 ? 1 : 0;
      };
      for (int d = -reach; d <= reach; ++d) {
        const int mn = mi + d;
        const double x = p.steep ? mn : major, y = p.steep ? major : mn;
        const double dist = std::abs(x * c + y * sn - l.rho);
        const int e = at(edges, mn);
        if (e < 0) continue;
        // Backed: an edge pixel near the line whose gradient is across the line.
        if (e && dist <= tolerance_px) {
          const int lx = static_cast<int>(x) - rect.x, ly = static_cast<int>(y) - rect.y;
          if (segmentation::aligned(s.dx.at<short>(ly, lx), s.dy.at<short>(ly, lx), c, sn, cos_tol))
            on = 1;
        }
        // The pixels the line covers: within 1 px of it (a 2 px wide line).
        if (dist < 1.0) (e ? f : b) += 1;
      }
      p.backed[k + 1] = p.backed[k] + on;
      p.fg[k + 1] = p.fg[k] + f;
      p.bg[k + 1] = p.bg[k] + b;
    }
  }
}

void LineSupport::range(int i, const cv::Point2d& a, const cv::Point2d& b, int* ka, int* kb,
                        int* samples) const {
  const Profile& pr = profiles_[i];
  double ta = pr.steep ? a.y : a.x, tb = pr.steep ? b.y : b.x;
  if (ta > tb) std::swap(ta, tb);
  const int n = static_cast<int>(pr.backed.size()) - 1;
  *ka = std::clamp(static_cast<int>(std::ceil(ta)) - pr.first, 0, n);
  *kb = std::clamp(static_cast<int>(std::floor(tb)) - pr.first + 1, 0, n);
  *samples = std::max(1, static_cast<int>(std::floor(tb) - std::ceil(ta)) + 1);
}

SideCount LineSupport::count(int i, const cv::Point2d& a, const cv::Point2d& b) const {
  const Profile& pr = profiles_[i];
  int ka = 0, kb = 0;
  SideCount sc;
  range(i, a, b, &ka, &kb, &sc.samples);
  if (kb > ka) {
    sc.backed = std::min(pr.backed[kb] - pr.backed[ka], sc.samples);
    sc.foreground = pr.fg[kb] - pr.fg[ka];
    sc.background = pr.bg[kb] - pr.bg[ka];
  }
  return sc;
}

bool LineSupport::at(int i, int major, cv::Point* px) const {
  const Profile& pr = profiles_[i];
  const double rho = lines_[i].rho;
  const int minor = cvRound(pr.steep ? (rho - major * pr.s) / pr.c : (rho - major * pr.c) / pr.s);
  *px = pr.steep ? cv::Point(minor - rect_.x, major - rect_.y)
                 : cv::Point(major - rect_.x, minor - rect_.y);
  return px->x >= 0 && px->y >= 0 && px->x < rect_.width && px->y < rect_.height;
}

std::vector<cv::Point2d> LineSupport::freeRunEnds(int i, int min_run, int max_gap) const {
  const Profile& pr = profiles_[i];
  const int n = static_cast<int>(pr.backed.size()) - 1;
  std::vector<cv::Point2d> ends;
  auto on = [&](int k) { return pr.backed[k + 1] > pr.backed[k]; };
  // Free: the samples just beyond are inside the ROI and not hidden.
  auto free_beyond = [&](int k, int step) {
    for (int d = 1; d <= 3; ++d) {
      cv::Point px;
      const int kk = k + d * step;
      if (kk < 0 || kk >= n || !at(i, pr.first + kk, &px)) return false;
      if (!labels_.empty() && labels_.at<uchar>(px)) return false;
    }
    return true;
  };
  auto point = [&](int k) {
    const double major = pr.first + k, rho = lines_[i].rho;
    const double minor = pr.steep ? (rho - major * pr.s) / pr.c : (rho - major * pr.c) / pr.s;
    return pr.steep ? cv::Point2d(minor, major) : cv::Point2d(major, minor);
  };
  int k = 0;
  while (k < n) {
    if (!on(k)) {
      ++k;
      continue;
    }
    const int start = k;
    int last = k;
    for (int gap = 0; k < n && gap <= max_gap; ++k) {
      if (on(k)) {
        last = k;
        gap = 0;
      } else {
        ++gap;
      }
    }
    if (last - start + 1 >= min_run) {
      if (free_beyond(start, -1)) ends.push_back(point(start));
      if (free_beyond(last, 1)) ends.push_back(point(last));
    }
    k = last + 1;
  }
  return ends;
}

void LineSupport::hide(const cv::Mat& labels) {
  labels_ = labels;
  crosses_.assign(profiles_.size(), 0);
  touches_.assign(profiles_.size(), 0);
  constexpr int kRun = 6, kGap = 3;  // an edge run of kRun samples within kGap of the label
  for (size_t i = 0; i < profiles_.size(); ++i) {
    Profile& p = profiles_[i];
    const int n = static_cast<int>(p.backed.size()) - 1;
    p.hid.assign(n + 1, 0);
    p.hid_backed.assign(n + 1, 0);
    p.hid_fg.assign(n + 1, 0);
    p.hid_bg.assign(n + 1, 0);
    int run = 0, gap = 0, run_start = 0, hidden_end = -1000;
    uint8_t last = 0;
    for (int k = 0; k < n; ++k) {
      cv::Point px;
      const uint8_t l = at(static_cast<int>(i), p.first + k, &px) ? labels.at<uchar>(px) : 0;
      crosses_[i] |= l;
      if (l) {
        if (run >= kRun && gap <= kGap) touches_[i] |= l;  // a run that stops at it
        run = gap = 0;
        last = l;
        hidden_end = k;
      } else if (p.backed[k + 1] > p.backed[k]) {
        if (run == 0 || gap > kGap) run = 0, run_start = k;
        ++run;
        gap = 0;
        if (run >= kRun && last && run_start - hidden_end <= kGap + 1)
          touches_[i] |= last;  // starts at it
      } else if (++gap > kGap) {
        run = 0;
      }
      const int h = l != 0;
      p.hid[k + 1] = p.hid[k] + h;
      p.hid_backed[k + 1] = p.hid_backed[k] + h * (p.backed[k + 1] - p.backed[k]);
      p.hid_fg[k + 1] = p.hid_fg[k] + h * (p.fg[k + 1] - p.fg[k]);
      p.hid_bg[k + 1] = p.hid_bg[k] + h * (p.bg[k + 1] - p.bg[k]);
    }
  }
}

SideCount LineSupport::countSeen(int i, const cv::Point2d& a, const cv::Point2d& b, uint8_t bits,
                                 int* hidden_samples) const {
  const Profile& pr = profiles_[i];
  int ka = 0, kb = 0;
  SideCount sc;
  range(i, a, b, &ka, &kb, &sc.samples);
  int h = 0;
  if (kb > ka && (crosses(i) & ~bits) == 0) {
    // Every label on this line is one of `bits`: the hidden samples are the labelled ones.
    h = pr.hid[kb] - pr.hid[ka];
    sc.backed = pr.backed[kb] - pr.backed[ka] - (pr.hid_backed[kb] - pr.hid_backed[ka]);
    sc.foreground = pr.fg[kb] - pr.fg[ka] - (pr.hid_fg[kb] - pr.hid_fg[ka]);
    sc.background = pr.bg[kb] - pr.bg[ka] - (pr.hid_bg[kb] - pr.hid_bg[ka]);
  } else {
    for (int k = ka; k < kb; ++k) {
      cv::Point px;
      if (at(i, pr.first + k, &px) && (labels_.at<uchar>(px) & bits)) {
        ++h;
        continue;
      }
      sc.backed += pr.backed[k + 1] - pr.backed[k];
      sc.foreground += pr.fg[k + 1] - pr.fg[k];
      sc.background += pr.bg[k + 1] - pr.bg[k];
    }
  }
  sc.samples = std::max(0, sc.samples - h);
  sc.backed = std::min(sc.backed, sc.samples);
  if (hidden_samples) *hidden_samples = h;
  return sc;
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

std::vector<Line> hiddenSideLines(const segmentation::Segmentation& s, const LineSupport& support,
                                  const cv::Mat& labels, const std::vector<Line>& existing,
                                  const FeatureOptions& o) {
  std::vector<Line> out;
  const cv::Rect& r = s.roi.rect;
  const double cos_tol = std::cos(o.alignment_tol_deg * CV_PI / 180.0);
  std::optional<cv::Matx33d> H_inv;
  if (s.roi.image_from_desk) H_inv = s.roi.image_from_desk->inv();
  auto roi_px = [&](const cv::Point2d& p, cv::Point* q) {
    *q = cv::Point(cvRound(p.x) - r.x, cvRound(p.y) - r.y);
    return q->x >= 0 && q->y >= 0 && q->x < r.width && q->y < r.height;
  };
  // The seen stretch from p along dir, up to the first hidden sample: the offset across it (along
  // nrm) of its aligned edge pixels (median, within 3 px), when they back at least 70 % of at
  // least hidden_side_min_seen_px samples after that shift.
  auto seen = [&](const cv::Point2d& p, const cv::Point2d& dir, const cv::Point2d& nrm,
                  double* shift) {
    std::vector<std::pair<int, int>> hits;  // (sample, offset)
    int samples = 0;
    for (int t = 3; t < 3 + o.hidden_side_seen_px; ++t) {  // past the corner's blur
      cv::Point q;
      if (!roi_px(p + dir * t, &q) || labels.at<uchar>(q)) break;
      ++samples;
      for (int off = -3; off <= 3; ++off) {
        if (!roi_px(p + dir * t + nrm * off, &q)) continue;
        if (s.edges.at<uchar>(q) &&
            segmentation::aligned(s.dx.at<short>(q), s.dy.at<short>(q), nrm.x, nrm.y, cos_tol))
          hits.emplace_back(t, off);
      }
    }
    if (samples < o.hidden_side_min_seen_px || hits.empty()) return false;
    // The offset from the stretch next to the corner (the occluder's outline is only estimated:
    // the side may vanish under it before the mask begins).
    std::vector<int> offs;
    for (const auto& h : hits)
      if (h.first < 3 + 2 * o.hidden_side_min_seen_px) offs.push_back(h.second);
    if (offs.empty()) return false;
    std::nth_element(offs.begin(), offs.begin() + offs.size() / 2, offs.end());
    *shift = offs[offs.size() / 2];
    std::vector<uint8_t> backed(samples + 3, 0);
    for (const auto& h : hits)
      if (std::abs(h.second - *shift) <= 1) backed[h.first] = 1;
    // The seen stretch ends at the mask or where two samples in a row are not backed.
    int n_backed = 0, length = 0;
    for (int t = 3; t < 3 + samples; ++t) {
      if (!backed[t] && (t + 1 >= 3 + samples || !backed[t + 1])) break;
      n_backed += backed[t];
      ++length;
    }
    return length >= o.hidden_side_min_seen_px && n_backed >= 0.7 * length;
  };
  auto reaches = [&](const cv::Point2d& p, const cv::Point2d& dir) {
    for (double t = o.hidden_side_seen_px; t <= o.hidden_side_reach_px; t += 1.0) {
      cv::Point q;
      if (!roi_px(p + dir * t, &q)) return false;
      if (labels.at<uchar>(q)) return true;
    }
    return false;
  };
  auto known = [&](const Line& l, const cv::Point2d& p) {
    for (const std::vector<Line>* set : {&existing, static_cast<const std::vector<Line>*>(&out)})
      for (const Line& e : *set) {
        double da = std::abs(e.theta - l.theta);
        if (da > CV_PI / 2) da = CV_PI - da;
        if (da < 2.0 * CV_PI / 180 && std::abs(e.distance(p)) < 2.0) return true;
      }
    return false;
  };
  for (int i = 0; i < static_cast<int>(s.lines.size()); ++i) {
    const Line& a = s.lines[i];
    for (const cv::Point2d& p : support.freeRunEnds(i, o.hidden_side_run_px, 3)) {
      // The direction across a at p, perpendicular on the desk.
      cv::Point2d dir = a.normal();
      if (H_inv) {
        const cv::Vec3d P = *H_inv * cv::Vec3d(p.x, p.y, 1.0);
        const cv::Vec3d ld =
            s.roi.image_from_desk->t() * cv::Vec3d(std::cos(a.theta), std::sin(a.theta), -a.rho);
        const double nn = std::hypot(ld[0], ld[1]);
        if (std::abs(P[2]) < 1e-12 || nn < 1e-12) continue;
        const double eps = 1e-3 * std::max(1.0, std::hypot(P[0] / P[2], P[1] / P[2]));
        const cv::Vec3d Q(P[0] / P[2] + eps * ld[0] / nn, P[1] / P[2] + eps * ld[1] / nn, 1.0);
        const cv::Vec3d q = *s.roi.image_from_desk * Q;
        if (std::abs(q[2]) < 1e-12) continue;
        dir = cv::Point2d(q[0] / q[2], q[1] / q[2]) - p;
        const double len = cv::norm(dir);
        if (len < 1e-12) continue;
        dir /= len;
      }
      const cv::Point2d nrm(-dir.y, dir.x);
      for (const double sign : {1.0, -1.0}) {
        double shift = 0;
        if (!seen(p, dir * sign, nrm, &shift) || !reaches(p, dir * sign)) continue;
        const cv::Point2d at = p + nrm * shift;
        Line d;
        d.theta = std::atan2(nrm.y, nrm.x);
        d.rho = at.dot(nrm);
        if (d.theta < 0) {
          d.theta += CV_PI;
          d.rho = -d.rho;
        }
        if (d.theta >= CV_PI) d.theta -= CV_PI;
        if (!known(d, at)) out.push_back(d);
        break;
      }
    }
  }
  return out;
}

std::vector<Candidate> findCandidates(const segmentation::Segmentation& s, const FeatureOptions& o,
                                      bool* truncated, const Occluders* occluders) {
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
  LineSupport support(s, o.support_tolerance_px, o.alignment_tol_deg);
  if (occluded && lines.size() >= 3) {
    support.hide(hidden);
    const std::vector<Line> extra = hiddenSideLines(s, support, hidden, lines, o);
    lines.insert(lines.end(), extra.begin(), extra.end());
    support.add(s, extra);
  }
  const int n = static_cast<int>(lines.size());
  if (n < 4) return out;
  // With occluders, only outlines with a side line over one can run under it.
  std::vector<uint8_t> crosses(n, 0), touches(n, 0);
  if (occluded) {
    support.hide(hidden);
    for (int i = 0; i < n; ++i) crosses[i] = support.crosses(i), touches[i] = support.touches(i);
  }
  auto quadBounds = [](const Quad& q) {
    const double x0 = std::min({q[0].x, q[1].x, q[2].x, q[3].x}),
                 y0 = std::min({q[0].y, q[1].y, q[2].y, q[3].y});
    const double x1 = std::max({q[0].x, q[1].x, q[2].x, q[3].x}),
                 y1 = std::max({q[0].y, q[1].y, q[2].y, q[3].y});
    return cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
  };
  std::vector<cv::Rect2d> occluder_bounds;
  if (occluded)
    for (const Quad& q : occluders->outlines) occluder_bounds.push_back(quadBounds(q));

  const double par_tol = o.parallel_tol_deg * CV_PI / 180.0;
  const double perp_tol = o.perpendicular_tol_deg * CV_PI / 180.0;
  // Angles are compared on the desk plane when its homography is known (the paper's 12 degree
  // tolerances then hold for any viewing angle), in the image otherwise.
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
    for (const double shift : {-CV_PI, 0.0, CV_PI}) add_range(std::max(0.0, lo + shift), std::min(CV_PI, hi + shift));
    std::sort(partners.begin(), partners.end());
    partners.erase(std::unique(partners.begin(), partners.end()), partners.end());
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
      const uint8_t all_bits =
          occluded ? static_cast<uint8_t>((1u << occluders->outlines.size()) - 1) : 0;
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
          const bool maybe_inside = ob.x >= qb.x - 4 && ob.y >= qb.y - 4 &&
                                    ob.br().x <= qb.br().x + 4 && ob.br().y <= qb.br().y + 4;
          if (maybe_inside && quadInside(occluders->outlines[j], q, 4.0))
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
        } else if (occluded) {
          cv::Point px(cvRound(at.x) - s.roi.rect.x, cvRound(at.y) - s.roi.rect.y);
          if (px.inside(cv::Rect({}, hidden.size())) && (hidden.at<uchar>(px) & bits)) ++corners_ok;
        }
      }
      if (corners_ok < o.min_backed_corners) continue;
      if (occluded) {
        // Share of the area under the occluders' tops (their side faces are only estimated),
        // sampled on a 16 x 16 grid of the quad's bilinear parametrisation (a few per cent is
        // all the tests need).
        int under = 0;
        for (int u = 0; u < 16; ++u)
          for (int w = 0; w < 16; ++w) {
            const double fu = (u + 0.5) / 16, fw = (w + 0.5) / 16;
            const cv::Point2d p =
                (1 - fw) * ((1 - fu) * q[0] + fu * q[1]) + fw * ((1 - fu) * q[3] + fu * q[2]);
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
      }
      const int shift = topLeftShift(q);
      for (int k = 0; k < 4; ++k) {
        c.corners[k] = q[(k + shift) % 4];
        c.lines[k] = side_line[(k + shift) % 4];
      }
      const std::array<double, 4> sup = c.side_support;
      for (int k = 0; k < 4; ++k) c.side_support[k] = sup[(k + shift) % 4];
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
    if (a.meanSupport() != b.meanSupport()) return a.meanSupport() > b.meanSupport();
    return a.area_px > b.area_px;
  });
  return out;
}

}  // namespace rovis::features
