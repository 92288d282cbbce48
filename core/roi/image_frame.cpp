#include "roi/image_frame.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace rovis::roi {

void FrameOptions::check() const {
  if (!(max_level >= 0 && max_level < 255) || !(level_of_median >= 0) ||
      !(min_dark_fraction > 0 && min_dark_fraction <= 1) ||
      !(max_fraction >= 0 && max_fraction < 0.5) || blend_px < 0)
    throw Error(ErrorCode::kBadArgument, "frame options out of range");
}

namespace {

int medianGrey(const cv::Mat& grey) {
  int hist[256] = {};
  for (int y = 0; y < grey.rows; ++y) {
    const uchar* r = grey.ptr<uchar>(y);
    for (int x = 0; x < grey.cols; ++x) ++hist[r[x]];
  }
  const long half = static_cast<long>(grey.total()) / 2;
  long sum = 0;
  for (int v = 0; v < 256; ++v)
    if ((sum += hist[v]) > half) return v;
  return 255;
}

// Dark pixels in row (or column) i, counted over the extent not yet trimmed by the other sides.
double darkFraction(const cv::Mat& grey, bool row, int i, int from, int to, int level) {
  int dark = 0;
  for (int j = from; j < to; ++j) dark += (row ? grey.at<uchar>(i, j) : grey.at<uchar>(j, i)) <= level;
  return to > from ? static_cast<double>(dark) / (to - from) : 0.0;
}

}  // namespace

cv::Rect contentArea(const cv::Mat& grey, const FrameOptions& o) {
  o.check();
  if (grey.empty() || grey.type() != CV_8UC1)
    throw Error(ErrorCode::kBadImage, "frame detection needs a non-empty 8-bit grey image");
  const cv::Rect whole(0, 0, grey.cols, grey.rows);
  if (!o.enabled) return whole;
  // The median is only needed where an edge row is dark at the highest level.
  const bool any = [&] {
    const int hi = static_cast<int>(std::floor(o.max_level));
    return darkFraction(grey, true, 0, 0, grey.cols, hi) >= o.min_dark_fraction ||
           darkFraction(grey, true, grey.rows - 1, 0, grey.cols, hi) >= o.min_dark_fraction ||
           darkFraction(grey, false, 0, 0, grey.rows, hi) >= o.min_dark_fraction ||
           darkFraction(grey, false, grey.cols - 1, 0, grey.rows, hi) >= o.min_dark_fraction;
  }();
  if (!any) return whole;
  const int level = static_cast<int>(std::floor(std::min(o.max_level, o.level_of_median * medianGrey(grey))));
  const int max_x = static_cast<int>(o.max_fraction * grey.cols);
  const int max_y = static_cast<int>(o.max_fraction * grey.rows);
  // Rows first, then columns over the rows that remain (a frame's corners are in both).
  int top = 0, bottom = 0, left = 0, right = 0;
  while (top < max_y && darkFraction(grey, true, top, 0, grey.cols, level) >= o.min_dark_fraction) ++top;
  while (bottom < max_y &&
         darkFraction(grey, true, grey.rows - 1 - bottom, 0, grey.cols, level) >= o.min_dark_fraction)
    ++bottom;
  const int y0 = top, y1 = grey.rows - bottom;
  while (left < max_x && darkFraction(grey, false, left, y0, y1, level) >= o.min_dark_fraction) ++left;
  while (right < max_x &&
         darkFraction(grey, false, grey.cols - 1 - right, y0, y1, level) >= o.min_dark_fraction)
    ++right;
  auto grow = [&](int n) { return n > 0 ? n + o.blend_px : 0; };
  const cv::Rect r(grow(left), grow(top), grey.cols - grow(left) - grow(right),
                   grey.rows - grow(top) - grow(bottom));
  return r.width > 0 && r.height > 0 ? r & whole : cv::Rect();
}

}  // namespace rovis::roi
