#include "segmentation/boundary_segmentation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "segmentation/hough_accumulator.h"
#include "segmentation/line_explainer.h"
#include "segmentation/line_refinement.h"

namespace rovis::segmentation {
namespace {

[[noreturn]] void bad(const std::string& m) { throw Error(ErrorCode::kBadArgument, m); }


}  // namespace

void BoundaryOptions::check() const {
  if (!(canny_high >= 0 && canny_high <= 2000)) bad("Canny high threshold T_H must be in [0, 2000]");
  if (!(low_ratio > 0 && low_ratio <= 1)) bad("Canny low ratio must be in (0, 1]");
  if (hough_threshold < 0) bad("Hough threshold T_HG must not be negative");
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 10)) bad("blur sigma must be in [0, 10] px");
  if (!(rho_step_px > 0) || !(theta_step_deg > 0 && theta_step_deg <= 10))
    bad("Hough resolution must be positive (theta step at most 10 degrees)");
  if (!(merge_angle_deg >= 0) || !(merge_distance_px >= 0)) bad("merge tolerances must be >= 0");
  if (max_lines < 1) bad("max_lines must be at least 1");
  if (!(alignment_tol_deg > 0 && alignment_tol_deg <= 90)) bad("alignment tolerance must be in (0, 90] degrees");
  if (max_gap_px < 1) bad("max gap must be at least 1 px");
  if (!(bridge_tol_deg >= 0 && bridge_tol_deg <= 90)) bad("bridge tolerance must be in [0, 90] degrees");
  if (min_line_px < 1) bad("minimum line evidence must be at least 1 px");
  if (!(chroma_sharpen_amount >= 0 && chroma_sharpen_amount <= 10) ||
      !(chroma_sharpen_sigma_px > 0 && chroma_sharpen_sigma_px <= 10))
    bad("the chroma sharpening's amount must be in [0, 10] and its sigma in (0, 10] px");
  if (max_maxima < 1) bad("max_maxima must be at least 1");
}

bool intersect(const Line& a, const Line& b, cv::Point2d* p) {
  const double c1 = std::cos(a.theta), s1 = std::sin(a.theta);
  const double c2 = std::cos(b.theta), s2 = std::sin(b.theta);
  const double det = c1 * s2 - s1 * c2;
  if (std::abs(det) < 1e-9) return false;
  p->x = (a.rho * s2 - b.rho * s1) / det;
  p->y = (b.rho * c1 - a.rho * c2) / det;
  return true;
}

cv::Mat toGrey(const cv::Mat& image) {
  if (image.empty()) throw Error(ErrorCode::kBadImage, "empty image");
  if (image.depth() != CV_8U) throw Error(ErrorCode::kBadImage, "image must be 8-bit");
  cv::Mat grey;
  if (image.channels() == 1)
    grey = image;
  else if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else
    throw Error(ErrorCode::kBadImage, "image must have 1, 3 or 4 channels");
  return grey;
}

cv::Mat toWorking(const cv::Mat& image) {
  if (image.empty()) throw Error(ErrorCode::kBadImage, "empty image");
  if (image.depth() != CV_8U) throw Error(ErrorCode::kBadImage, "image must be 8-bit");
  if (image.channels() == 1 || image.channels() == 3) return image;
  if (image.channels() == 4) {
    cv::Mat bgr;
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
    return bgr;
  }
  throw Error(ErrorCode::kBadImage, "image must have 1, 3 or 4 channels");
}

cv::Mat edgeImage(const cv::Mat& image, const ImageRoi& roi, const BoundaryOptions& o) {
  if (!o.jpeg_chroma || image.channels() != 3 || !(o.chroma_sharpen_amount > 0)) return image;
  const cv::Rect inside = roi.rect & cv::Rect(0, 0, image.cols, image.rows);
  // Over the ROI and what the smoothing and the sharpening reach beyond it.
  const int pad = static_cast<int>(std::ceil(3 * o.blur_sigma_px + 3 * o.chroma_sharpen_sigma_px)) + 4;
  const cv::Rect window =
      (inside + cv::Size(2 * pad, 2 * pad) - cv::Point(pad, pad)) & cv::Rect(0, 0, image.cols, image.rows);
  cv::Mat ycc;
  cv::cvtColor(image(window), ycc, cv::COLOR_BGR2YCrCb);
  std::array<cv::Mat, 3> ch;
  cv::split(ycc, ch.data());
  for (int c = 1; c < 3; ++c) {
    cv::Mat f, blurred;
    ch[c].convertTo(f, CV_32F);
    cv::GaussianBlur(f, blurred, cv::Size(), o.chroma_sharpen_sigma_px, o.chroma_sharpen_sigma_px,
                     cv::BORDER_REPLICATE);
    cv::Mat sharp = f + o.chroma_sharpen_amount * (f - blurred);
    sharp.convertTo(ch[c], CV_8U);  // rounded and saturated
  }
  cv::merge(ch.data(), 3, ycc);
  cv::Mat out = image.clone();
  cv::cvtColor(ycc, out(window), cv::COLOR_YCrCb2BGR);
  return out;
}

cv::Mat smoothRoi(const cv::Mat& grey, const ImageRoi& roi, double sigma) {
  // Blur a slightly larger window so the ROI border sees real neighbours, not replicated pixels.
  const int pad = static_cast<int>(std::ceil(3 * sigma)) + 2;
  // Not into a dark frame round the image (roi.content), whose border would blur in as an edge.
  const cv::Rect image(0, 0, grey.cols, grey.rows);
  const cv::Rect outer = ((roi.rect + cv::Size(2 * pad, 2 * pad) - cv::Point(pad, pad)) &
                          (roi.content.empty() ? image : roi.content & image)) |
                         (roi.rect & image);
  cv::Mat window = grey(outer), blurred;
  if (sigma > 0)
    cv::GaussianBlur(window, blurred, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  else
    blurred = window;
  return blurred(roi.rect - outer.tl()).clone();
}

void gradients(const cv::Mat& smoothed, cv::Mat* dx, cv::Mat* dy) {
  cv::Sobel(smoothed, *dx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Sobel(smoothed, *dy, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
  const int cn = smoothed.channels();
  if (cn == 1) return;
  // Per pixel the channel with the largest gradient energy in its 3x3 neighbourhood (first one
  // on ties). Choosing by the pixel's own magnitude, as cv::Canny does for colour, can switch
  // channels between neighbours across an edge and break non-maximum suppression into double
  // edges; the neighbourhood keeps one channel across the edge profile.
  // Energies are exact integers (a 3x3 Sobel of 8-bit data is at most 1020, nine squares sum
  // below 2^25), summed over 3 rows then 3 columns with the border replicated, one output row at
  // a time from a ring of three energy rows.
  const int W = smoothed.cols, H = smoothed.rows, wc = W * cn;
  std::vector<int32_t> ring(static_cast<size_t>(3) * wc), col(static_cast<size_t>(wc)),
      box(static_cast<size_t>(wc));
  auto energyRow = [&](int y, int32_t* e) {
    const short* px = dx->ptr<short>(y);
    const short* py = dy->ptr<short>(y);
    for (int i = 0; i < wc; ++i) e[i] = px[i] * px[i] + py[i] * py[i];
  };
  auto rowOf = [&](int y) { return ring.data() + static_cast<size_t>(((y % 3) + 3) % 3) * wc; };
  energyRow(0, rowOf(0));
  if (H > 1) energyRow(1, rowOf(1));
  cv::Mat ox(smoothed.size(), CV_16S), oy(smoothed.size(), CV_16S);
  for (int y = 0; y < H; ++y) {
    if (y + 1 < H && y >= 1) energyRow(y + 1, rowOf(y + 1));
    const int32_t* up = rowOf(std::max(y - 1, 0));
    const int32_t* mid = rowOf(y);
    const int32_t* dn = rowOf(std::min(y + 1, H - 1));
    for (int i = 0; i < wc; ++i) col[i] = up[i] + mid[i] + dn[i];
    // The 3x3 sums: the columns' sums of the pixel and its two neighbours (replicated at the
    // image's left and right borders).
    for (int i = cn; i < wc - cn; ++i) box[i] = col[i - cn] + col[i] + col[i + cn];
    for (int c = 0; c < cn; ++c) {
      const int r = (W - 1) * cn + c, rl = std::max(W - 2, 0) * cn + c;
      box[c] = col[c] + col[c] + col[std::min(1, W - 1) * cn + c];
      box[r] = col[rl] + col[r] + col[r];
    }
    const short* px = dx->ptr<short>(y);
    const short* py = dy->ptr<short>(y);
    short* qx = ox.ptr<short>(y);
    short* qy = oy.ptr<short>(y);
    for (int x = 0; x < W; ++x) {
      const int xm = x * cn;
      int best = 0;
      int32_t be = box[xm];
      for (int c = 1; c < cn; ++c)
        if (box[xm + c] > be) be = box[xm + c], best = c;
      qx[x] = px[xm + best];
      qy[x] = py[xm + best];
    }
  }
  *dx = ox;
  *dy = oy;
}

cv::Mat cannyEdges(const cv::Mat& dx, const cv::Mat& dy, const ImageRoi& roi, double canny_high,
                   double low_ratio) {
  cv::Mat edges;
  cv::Canny(dx, dy, edges, low_ratio * canny_high, canny_high, true);
  if (!roi.mask.empty()) edges.setTo(0, roi.mask == 0);
  return edges;
}

std::vector<Line> houghLines(const cv::Mat& edges, const cv::Mat& dx, const cv::Mat& dy,
                             const cv::Point& offset, const BoundaryOptions& o, int* raw_count) {
  std::vector<cv::Vec3f> raw;
  if (o.rho_step_px == 1.0 && o.theta_step_deg == 1.0) {
    // cv::HoughLines' result at its default cells, from votes cast four angles at a time.
    HoughAccumulator acc(edges.size());
    acc.add(edges);
    raw = acc.maxima(std::max(o.hough_threshold, 1));
  } else {
    cv::HoughLines(edges, raw, o.rho_step_px, o.theta_step_deg * CV_PI / 180.0,
                   std::max(o.hough_threshold, 1));
  }
  if (raw_count) *raw_count = static_cast<int>(raw.size());
  // OpenCV returns the maxima strongest first; keep that order stable for equal votes.
  std::stable_sort(raw.begin(), raw.end(),
                   [](const cv::Vec3f& a, const cv::Vec3f& b) { return a[2] > b[2]; });
  // Explain the edge pixels away, strongest line first (LineExplainer); a maximum is a line at
  // T_HG when more than T_HG of its edge pixels are its own.
  LineExplainer explainer(edges, dx, dy, o);
  std::vector<Line> lines;
  std::vector<int> own_run;
  if (static_cast<int>(raw.size()) > o.max_maxima) raw.resize(static_cast<size_t>(o.max_maxima));
  for (const auto& m : raw) {
    const int own = explainer.explain(m);
    if (own <= o.hough_threshold) continue;
    Line l;
    l.theta = m[1];
    l.votes = static_cast<int>(m[2]);
    // Shift from ROI to full-image coordinates: rho' = rho + offset . n
    l.rho = m[0] + offset.x * std::cos(l.theta) + offset.y * std::sin(l.theta);
    lines.push_back(l);
    own_run.push_back(own);
  }
  if (static_cast<int>(lines.size()) <= o.max_lines) return lines;
  // More lines than the cap: keep those with the longest own evidence, in the order above.
  // Not the most votes: where a grained desk top floods the ROI with edges, its long lines
  // collect votes from scattered grain across the whole desk and would push every book side
  // out (simulated scene 2 at T_H = 40: 120 grain lines, no candidate), while a book's side is
  // one contiguous run.
  std::vector<int> idx(lines.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return own_run[a] > own_run[b]; });
  idx.resize(static_cast<size_t>(o.max_lines));
  std::sort(idx.begin(), idx.end());
  std::vector<Line> kept;
  kept.reserve(idx.size());
  for (int i : idx) kept.push_back(lines[i]);
  return kept;
}

Segmentation segment(const cv::Mat& image, const ImageRoi& roi, const BoundaryOptions& o) {
  o.check();
  const cv::Mat work = toWorking(image);
  if ((roi.rect & cv::Rect(0, 0, work.cols, work.rows)) != roi.rect || roi.rect.empty())
    throw Error(ErrorCode::kBadArgument, "ROI lies outside the image");
  if (!roi.mask.empty() && (roi.mask.size() != roi.rect.size() || roi.mask.type() != CV_8U))
    throw Error(ErrorCode::kBadArgument, "ROI mask must be CV_8U and the size of the ROI");
  Segmentation s;
  s.roi = roi;
  s.smoothed = smoothRoi(edgeImage(work, roi, o), roi, o.blur_sigma_px);
  gradients(s.smoothed, &s.dx, &s.dy);
  s.edges = cannyEdges(s.dx, s.dy, roi, o.canny_high, o.low_ratio);
  s.lines = houghLines(s.edges, s.dx, s.dy, roi.rect.tl(), o, &s.raw_line_count);
  if (o.refine_lines) refineLines(s, o.alignment_tol_deg, {}, &s.lines);
  return s;
}

}  // namespace rovis::segmentation
