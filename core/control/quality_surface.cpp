#include "control/quality_surface.h"

#include <algorithm>
#include <cstdio>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "control/nested_canny.h"
#include "segmentation/hough_accumulator.h"

namespace rovis::control {

void SurfaceGrid::check() const {
  if (th_step < 1 || thg_step < 1) throw Error(ErrorCode::kBadArgument, "surface step must be at least 1");
  if (th_min < 0 || th_max > 255 || th_min > th_max)
    throw Error(ErrorCode::kBadArgument, "surface T_H range must lie in [0, 255]");
  if (thg_min < 0 || thg_max > 100 || thg_min > thg_max)
    throw Error(ErrorCode::kBadArgument, "surface T_HG range must lie in [0, 100]");
}

double QualitySurface::maximum(cv::Point* at) const {
  double best = -1;
  for (int r = 0; r < y.rows; ++r)
    for (int c = 0; c < y.cols; ++c)
      if (y.at<double>(r, c) > best) {
        best = y.at<double>(r, c);
        if (at) *at = {c, r};
      }
  return best;
}

SurfaceInput surfaceInput(const cv::Mat& image, const ImageRoi& roi,
                          const segmentation::BoundaryOptions& o) {
  o.check();
  const cv::Mat work = segmentation::toWorking(image);
  if ((roi.rect & cv::Rect(0, 0, work.cols, work.rows)) != roi.rect || roi.rect.empty())
    throw Error(ErrorCode::kBadArgument, "ROI lies outside the image");
  SurfaceInput in;
  const cv::Mat smoothed = segmentation::smoothRoi(segmentation::edgeImage(work, roi, o), roi, o.blur_sigma_px);
  segmentation::gradients(smoothed, &in.dx, &in.dy);
  in.mask = roi.mask;
  if (!in.mask.empty()) in.outside = in.mask == 0;
  in.area = roi.area();
  in.boundary = o;
  return in;
}

void surfaceEdges(const SurfaceInput& in, int canny_high, cv::Mat* out) {
  cv::Canny(in.dx, in.dy, *out, in.boundary.low_ratio * canny_high, canny_high, true);
  if (!in.mask.empty()) out->setTo(0, in.outside.empty() ? cv::Mat(in.mask == 0) : in.outside);
}

cv::Mat surfaceEdges(const SurfaceInput& in, int canny_high) {
  cv::Mat edges;
  surfaceEdges(in, canny_high, &edges);
  return edges;
}

namespace {

QualitySurface emptySurface(const SurfaceGrid& g) {
  g.check();
  QualitySurface s;
  s.grid = g;
  s.y = cv::Mat::zeros(g.thgCount(), g.thCount(), CV_64F);
  s.lines = cv::Mat::zeros(g.thgCount(), g.thCount(), CV_32S);
  return s;
}

void checkInput(const SurfaceInput& in) {
  if (in.dx.empty() || in.dx.type() != CV_16SC1 || in.dy.size() != in.dx.size() || in.dy.type() != CV_16SC1)
    throw Error(ErrorCode::kBadArgument, "surface input: derivatives must be CV_16S of one size");
  if (!(in.area > 0)) throw Error(ErrorCode::kBadArgument, "surface input: empty ROI");
}

}  // namespace

std::vector<cv::Vec3f> chainLines(const SurfaceInput& in, const cv::Mat& edges, int hough,
                                  cv::Mat* angles) {
  std::vector<cv::Vec3f> raw, out;
  cv::HoughLines(edges, raw, 1, CV_PI / 180, hough);
  if (static_cast<int>(raw.size()) > in.boundary.max_maxima) raw.resize(static_cast<size_t>(in.boundary.max_maxima));
  segmentation::LineExplainer explainer(edges, in.dx, in.dy, in.boundary);
  for (const auto& m : raw)
    if (explainer.explain(m) > hough) out.push_back(m);
  if (angles) *angles = explainer.gradientAngles().clone();
  return out;
}

QualitySurface naiveSurface(const SurfaceInput& in, const SurfaceGrid& grid, const QualityOptions& o) {
  checkInput(in);
  o.check();
  QualitySurface s = emptySurface(grid);
  for (int i = 0; i < grid.thCount(); ++i)
    for (int j = 0; j < grid.thgCount(); ++j) {
      const cv::Mat edges = surfaceEdges(in, grid.th(i));
      cv::Mat angles;
      const std::vector<cv::Vec3f> lines = chainLines(in, edges, grid.thg(j), &angles);
      const Quality q = qualityOf(edges, lines, in.area, o, angles);
      s.y.at<double>(j, i) = q.y;
      s.lines.at<int>(j, i) = std::min(q.lines, o.n_max + 1);
    }
  return s;
}

ColumnEvaluator::ColumnEvaluator(const SurfaceInput& in, const QualityOptions& o)
    : in_(in), o_(o) {
  o_.check();
}

void ColumnEvaluator::column(const cv::Mat& edges, const segmentation::HoughAccumulator& acc,
                             int thg_max, std::vector<double>* y, std::vector<int>* n_lines,
                             const int* removed_begin, const int* removed_end) {
  // Every maximum that can be a line (more votes than min_line_px), strongest first.
  const std::vector<cv::Vec3f> maxima =
      acc.maxima(in_.boundary.min_line_px, static_cast<size_t>(in_.boundary.max_maxima));
  const int cap = o_.n_max;
  y->assign(thg_max + 1, 0.0);
  n_lines->assign(thg_max + 1, cap + 1);
  if (explainer_ && removed_begin)
    explainer_->resetRemoving(edges, removed_begin, removed_end);
  else if (explainer_)
    explainer_->reset(edges, in_.dx, in_.dy);
  else
    explainer_.emplace(edges, in_.dx, in_.dy, in_.boundary);
  segmentation::LineExplainer& explainer = *explainer_;
  // Walked maxima that are lines for T_HG below `until` (the smaller of votes and own evidence),
  // not yet in the line set.
  struct Pending {
    int until;
    size_t index;
  };
  std::vector<Pending> pending;
  std::vector<detail::PreparedLine> P;
  std::vector<std::vector<uint8_t>> rel;
  struct Corner {
    bool inside = false;
    double t_low = 0, t_high = 0;  // along the line of lower and of higher index
  };
  std::vector<std::vector<Corner>> corner;
  struct Side {
    int line;
    double ta, tk;  // its corners' parameters on lines a and k
    int cov;        // edge steps covered between them on this line
  };
  std::vector<Side> Q;
  const double W = in_.dx.cols, H = in_.dx.rows;
  int64_t covered = 0;
  size_t walked = 0;
  // Walked lines that are lines at the current t (their `until` is above it): once more than
  // N_max, every T_HG from t down has y = 0, whatever the maxima not walked yet would add.
  int above = 0;
  for (int t = thg_max; t >= 0; --t) {
    for (const auto& p : pending)
      if (p.until == t + 1) ++above;  // lines at t that were not at t + 1
    if (above > cap) return;
    // The lines of T_HG = t need every maximum with more than t votes walked.
    for (; walked < maxima.size() && maxima[walked][2] > t; ++walked) {
      const int own = explainer.explain(maxima[walked]);
      if (own <= 0) continue;
      const int until = std::min(own, static_cast<int>(maxima[walked][2]));
      pending.push_back({until, walked});
      if (until > t && ++above > cap) return;
    }
    // Into the line set: the pending ones that are lines at t; the candidates using them are new.
    for (size_t p = 0; p < pending.size();) {
      if (pending[p].until <= t) {
        ++p;
        continue;
      }
      const size_t k = P.size();
      P.push_back(detail::prepareLine(maxima[pending[p].index], edges, explainer.gradientAngles(), o_.alignment_tol_deg));
      pending[p] = pending.back();
      pending.pop_back();
      rel.emplace_back(k + 1, 0);
      corner.emplace_back(k + 1);
      for (size_t a = 0; a < k; ++a) {
        rel[k][a] = static_cast<uint8_t>(detail::relation(P[a], P[k], o_));
        if (rel[k][a] != 2) continue;
        // Corner of a perpendicular pair, as detail::candidate() computes it.
        double X, Y;
        Corner& cr = corner[k][a];
        cr.inside = detail::meet(P[a], P[k], &X, &Y) && X >= 0 && Y >= 0 && X <= W - 1 && Y <= H - 1;
        cr.t_low = detail::along(P[a], X, Y);
        cr.t_high = detail::along(P[k], X, Y);
      }
      if (static_cast<int>(P.size()) > cap) break;
      // t on line u of its corner with line v.
      auto tOn = [&](size_t u, size_t v) { return u < v ? corner[v][u].t_low : corner[u][v].t_high; };
      auto cornerOk = [&](size_t u, size_t v) { return u < v ? corner[v][u].inside : corner[u][v].inside; };
      for (size_t a = 0; a < k; ++a) {
        if (rel[k][a] != 1) continue;
        // Lines perpendicular to both with both corners in the ROI and a long enough side
        // between them; any two of them that are parallel close a candidate.
        Q.clear();
        for (size_t x = 0; x < k; ++x) {
          const uint8_t rxa = x < a ? rel[a][x] : (x > a ? rel[x][a] : 0);
          if (rxa != 2 || rel[k][x] != 2 || !cornerOk(x, a) || !cornerOk(k, x)) continue;
          const double txa = tOn(x, a), txk = tOn(x, k);
          if (std::abs(txk - txa) < o_.min_side_px) continue;
          Q.push_back({static_cast<int>(x), tOn(a, x), corner[k][x].t_high, P[x].covered(txa, txk)});
        }
        for (size_t qc = 0; qc < Q.size(); ++qc)
          for (size_t qd = qc + 1; qd < Q.size(); ++qd) {
            const Side& c = Q[qc];
            const Side& d = Q[qd];  // c.line < d.line
            if (rel[d.line][c.line] != 1) continue;
            if (std::abs(c.ta - d.ta) < o_.min_side_px || std::abs(c.tk - d.tk) < o_.min_side_px) continue;
            covered += c.cov + d.cov + P[a].covered(c.ta, d.ta) + P[k].covered(c.tk, d.tk);
          }
      }
    }
    const int n = static_cast<int>(P.size());
    // More than N_max lines here, and so at every lower T_HG (the sets are nested): y = 0.
    if (n > cap) return;
    (*n_lines)[t] = n;
    (*y)[t] = qualityValue(n, covered, in_.area, cap);
  }
}

QualitySurface fastSurface(const SurfaceInput& in, const SurfaceGrid& grid, const QualityOptions& o) {
  checkInput(in);
  QualitySurface s = emptySurface(grid);
  ColumnEvaluator eval(in, o);
  segmentation::HoughAccumulator acc(in.dx.size());
  // Every column's Canny edges at once (the same maps as surfaceEdges()): each column's are the
  // previous column's minus the pixels that leave.
  std::vector<int> highs;
  for (int i = 0; i < grid.thCount(); ++i) highs.push_back(grid.th(i));
  const NestedCanny canny(in.dx, in.dy, in.mask, in.boundary.low_ratio, highs);
  cv::Mat previous = cv::Mat::zeros(in.dx.size(), CV_8U);
  // Two edge buffers in turn: the previous column's edges must survive the next column's (the
  // accumulator and the explainer update from them).
  cv::Mat buffers[2];
  std::vector<double> y;
  std::vector<int> n;
  int slot = 0;
  for (int i = 0; i < grid.thCount(); ++i) {
    cv::Mat& edges = buffers[slot];
    // Neighbouring T_H often give the very same edges (low T_H, where every gradient counts;
    // plateaus of the magnitude histogram): then the column is the previous one.
    bool same = false;
    if (i == 0) {
      canny.edges(0, &edges);
    } else {
      const size_t k = static_cast<size_t>(i - 1);
      same = canny.leavingBegin(k) == canny.leavingEnd(k);
      if (!same) {
        previous.copyTo(edges);
        uchar* e = edges.ptr<uchar>(0);  // continuous (copyTo allocates it whole)
        for (const int* p = canny.leavingBegin(k); p != canny.leavingEnd(k); ++p) e[*p] = 0;
      }
    }
    if (!same && i == 0) {
      acc.update(previous, edges);
      eval.column(edges, acc, grid.thg_max, &y, &n);
    } else if (!same) {
      const size_t k = static_cast<size_t>(i - 1);
      const int W = edges.cols;
      for (const int* p = canny.leavingBegin(k); p != canny.leavingEnd(k); ++p) acc.vote(*p % W, *p / W, -1);
      eval.column(edges, acc, grid.thg_max, &y, &n, canny.leavingBegin(k), canny.leavingEnd(k));
    }
    if (!same) {
      previous = edges;
      slot ^= 1;
    }
    for (int j = 0; j < grid.thgCount(); ++j) {
      s.y.at<double>(j, i) = y[grid.thg(j)];
      s.lines.at<int>(j, i) = n[grid.thg(j)];
    }
  }
  return s;
}

void writeSurfaceCsv(const QualitySurface& s, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw Error(ErrorCode::kFileNotFound, "cannot write surface CSV '" + path + "'");
    f << "canny_high,hough_threshold,y,lines\n";
    char buf[96];
    for (int i = 0; i < s.y.cols; ++i)
      for (int j = 0; j < s.y.rows; ++j) {
        std::snprintf(buf, sizeof buf, "%d,%d,%.9g,%d\n", s.grid.th(i), s.grid.thg(j),
                      s.y.at<double>(j, i), s.lines.at<int>(j, i));
        f << buf;
      }
    if (!f.flush()) throw Error(ErrorCode::kFileNotFound, "cannot write surface CSV '" + path + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(ErrorCode::kFileNotFound, "cannot write surface CSV '" + path + "'");
  }
}

cv::Mat renderSurface(const QualitySurface& s, const std::vector<cv::Point>& path, int scale) {
  scale = std::max(1, scale);
  const int W = s.y.cols * scale, H = s.y.rows * scale;
  const int left = 60, top = 30, bottom = 50, right = 110;
  cv::Mat out(H + top + bottom, W + left + right, CV_8UC3, cv::Scalar(255, 255, 255));
  const double ymax = std::max(1e-12, s.maximum());
  cv::Mat norm(s.y.size(), CV_8U);
  for (int r = 0; r < s.y.rows; ++r)
    for (int c = 0; c < s.y.cols; ++c)
      norm.at<uchar>(s.y.rows - 1 - r, c) = cv::saturate_cast<uchar>(255.0 * s.y.at<double>(r, c) / ymax);
  cv::Mat big, colour;
  cv::resize(norm, big, cv::Size(W, H), 0, 0, cv::INTER_NEAREST);
  cv::applyColorMap(big, colour, cv::COLORMAP_VIRIDIS);
  colour.copyTo(out(cv::Rect(left, top, W, H)));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar ink(30, 30, 30);
  // Pixel centre of grid value (T_H, T_HG).
  auto at = [&](double th, double thg) {
    const double c = (th - s.grid.th_min) / s.grid.th_step, r = (thg - s.grid.thg_min) / s.grid.thg_step;
    return cv::Point(left + static_cast<int>((c + 0.5) * scale), top + H - static_cast<int>((r + 0.5) * scale));
  };
  for (int th = 0; th <= 255; th += 50) {
    if (th < s.grid.th_min || th > s.grid.th_max) continue;
    const cv::Point p = at(th, s.grid.thg_min);
    cv::line(out, {p.x, top + H}, {p.x, top + H + 5}, ink);
    cv::putText(out, std::to_string(th), {p.x - 10, top + H + 20}, font, 0.4, ink, 1, cv::LINE_AA);
  }
  for (int thg = 0; thg <= 100; thg += 20) {
    if (thg < s.grid.thg_min || thg > s.grid.thg_max) continue;
    const cv::Point p = at(s.grid.th_min, thg);
    cv::line(out, {left - 5, p.y}, {left, p.y}, ink);
    cv::putText(out, std::to_string(thg), {left - 32, p.y + 4}, font, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::putText(out, "Canny T_H", {left + W / 2 - 40, top + H + 42}, font, 0.5, ink, 1, cv::LINE_AA);
  cv::putText(out, "T_HG", {4, top + H / 2}, font, 0.5, ink, 1, cv::LINE_AA);
  cv::putText(out, "quality y(T_H, T_HG)", {left, top - 10}, font, 0.5, ink, 1, cv::LINE_AA);
  // Colour bar.
  const int bx = left + W + 20, bw = 18;
  for (int r = 0; r < H; ++r) {
    cv::Mat v(1, 1, CV_8U, cv::Scalar(255 - 255 * r / std::max(1, H - 1))), c;
    cv::applyColorMap(v, c, cv::COLORMAP_VIRIDIS);
    cv::line(out, {bx, top + r}, {bx + bw, top + r}, cv::Scalar(c.at<cv::Vec3b>(0, 0)));
  }
  cv::rectangle(out, {bx, top}, {bx + bw, top + H}, ink);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", ymax);
  cv::putText(out, buf, {bx + bw + 4, top + 10}, font, 0.4, ink, 1, cv::LINE_AA);
  cv::putText(out, "0", {bx + bw + 4, top + H}, font, 0.4, ink, 1, cv::LINE_AA);
  // The controller's path and the operating point (its last point).
  for (size_t k = 1; k < path.size(); ++k)
    cv::line(out, at(path[k - 1].x, path[k - 1].y), at(path[k].x, path[k].y), cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  for (const auto& p : path) cv::circle(out, at(p.x, p.y), 2, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
  if (!path.empty()) {
    cv::drawMarker(out, at(path.back().x, path.back().y), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 14, 2);
  }
  return out;
}

}  // namespace rovis::control
