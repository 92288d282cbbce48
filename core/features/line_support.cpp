#include "features/line_support.h"

#include <algorithm>
#include <cmath>

namespace rovis::features {

using segmentation::Line;

LineSupport::LineSupport(const segmentation::Segmentation& s, double tolerance_px,
                         double alignment_tol_deg)
    : LineSupport(s, s.lines, tolerance_px, alignment_tol_deg) {}

LineSupport::LineSupport(const segmentation::Segmentation& s, const std::vector<Line>& lines,
                         double tolerance_px, double alignment_tol_deg)
    : rect_(s.roi.rect), edges_data_(s.edges.data), tolerance_px_(tolerance_px),
      alignment_tol_deg_(alignment_tol_deg) {
  add(s, lines);
}

bool LineSupport::builtFor(const segmentation::Segmentation& s, double tolerance_px,
                           double alignment_tol_deg) const {
  if (tolerance_px != tolerance_px_ || alignment_tol_deg != alignment_tol_deg_ ||
      s.edges.data != edges_data_ || s.roi.rect != rect_ || s.lines.size() > lines_.size())
    return false;
  for (size_t i = 0; i < s.lines.size(); ++i)
    if (s.lines[i].rho != lines_[i].rho || s.lines[i].theta != lines_[i].theta) return false;
  return true;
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
    // The minor axis's extent in the ROI; the major coordinate is inside it by construction.
    const int minor_lo = p.steep ? rect.x : rect.y, minor_hi = minor_lo + (p.steep ? rect.width : rect.height);
    // Steps from one minor coordinate to the next in the edge map and the derivatives.
    const size_t e_row = edges.step[0], x_row = s.dx.step[0], y_row = s.dy.step[0];
    const size_t e_step = p.steep ? 1 : e_row;
    const size_t x_step = p.steep ? sizeof(short) : x_row, y_step = p.steep ? sizeof(short) : y_row;
    for (int k = 0; k < n; ++k) {
      const int major = p.first + k;
      const double minor = p.steep ? (l.rho - major * sn) / c : (l.rho - major * c) / sn;
      const int mi = cvRound(minor);
      int on = 0, f = 0, b = 0;
      // The pixel at minor coordinate mn is at offset (mn - minor_lo) * step from the ROI's first
      // pixel on this row (steep) or column.
      const int d0 = std::max(-reach, minor_lo - mi), d1 = std::min(reach, minor_hi - 1 - mi);
      const size_t at_major = static_cast<size_t>(major - (p.steep ? rect.y : rect.x));
      const uchar* e_line = edges.data + (p.steep ? at_major * e_row : at_major);
      const uchar* dx_line = s.dx.data + (p.steep ? at_major * x_row : at_major * sizeof(short));
      const uchar* dy_line = s.dy.data + (p.steep ? at_major * y_row : at_major * sizeof(short));
      for (int d = d0; d <= d1; ++d) {
        const int mn = mi + d;
        const double x = p.steep ? mn : major, y = p.steep ? major : mn;
        const double dist = std::abs(x * c + y * sn - l.rho);
        const size_t o = static_cast<size_t>(mn - minor_lo);
        const bool e = e_line[o * e_step] != 0;
        // Backed: an edge pixel near the line whose gradient is across the line.
        if (e && dist <= tolerance_px &&
            segmentation::aligned(*reinterpret_cast<const short*>(dx_line + o * x_step),
                                  *reinterpret_cast<const short*>(dy_line + o * y_step), c, sn, cos_tol))
          on = 1;
        // The pixels the line covers: within 1 px of it (a 2 px wide line).
        if (dist < 1.0) (e ? f : b) += 1;
      }
      p.backed[k + 1] = p.backed[k] + on;
      p.fg[k + 1] = p.fg[k] + f;
      p.bg[k + 1] = p.bg[k] + b;
    }
  }
  if (!labels_.empty()) {  // hidden already: the new lines too
    crosses_.resize(lines_.size(), 0);
    touches_.resize(lines_.size(), 0);
    for (size_t i = first_new; i < lines_.size(); ++i) hideProfile(i);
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
  for (size_t i = 0; i < profiles_.size(); ++i) hideProfile(i);
}

void LineSupport::hideProfile(size_t i) {
  const cv::Mat& labels = labels_;
  constexpr int kRun = 6, kGap = 3;  // an edge run of kRun samples within kGap of the label
  {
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

}  // namespace rovis::features
