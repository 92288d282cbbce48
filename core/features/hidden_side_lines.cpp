// The hidden end of a book under an occluder (features/book_candidates.h, hiddenSideLines).
#include <algorithm>
#include <cmath>
#include <optional>

#include "features/book_candidates.h"

namespace rovis::features {

using segmentation::Line;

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

}  // namespace rovis::features
