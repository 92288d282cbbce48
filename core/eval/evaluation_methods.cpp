// The thresholding methods the evaluation compares: the paper's open loop and two automatic
// choices that users pick instead of a closed loop (which is core/control, wrapped as a Method in
// eval/closed_loop_method.h).
//
// The automatic ones follow the usual recipes, on grey levels of the ROI: "auto Canny" from the
// median (T_L = 0.67 m, T_H = 1.33 m) and Otsu's threshold as T_H with T_L = T_H / 2. The chain's
// Canny thresholds the L2 magnitude of 3x3 Sobel derivatives, whose scale is not that of grey
// levels; that is how these recipes are used in practice and part of what the comparison shows.
#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "eval/evaluation.h"

namespace rovis::eval {
namespace {

// The ROI's grey levels as one row (the mask's pixels only, when there is a mask).
cv::Mat roiPixels(const cv::Mat& grey, const ImageRoi& roi) {
  if (grey.type() != CV_8UC1) throw Error(ErrorCode::kBadImage, "ROI statistics need a grey image");
  const cv::Rect r = roi.rect & cv::Rect(0, 0, grey.cols, grey.rows);
  if (r.area() == 0) throw Error(ErrorCode::kBadArgument, "the ROI lies outside the image");
  const cv::Mat view = grey(r);
  std::vector<uchar> px;
  px.reserve(static_cast<size_t>(r.area()));
  for (int y = 0; y < r.height; ++y) {
    const uchar* g = view.ptr<uchar>(y);
    const uchar* m = roi.mask.empty() ? nullptr : roi.mask.ptr<uchar>(y + r.y - roi.rect.y);
    for (int x = 0; x < r.width; ++x)
      if (!m || m[x + r.x - roi.rect.x]) px.push_back(g[x]);
  }
  if (px.empty()) throw Error(ErrorCode::kBadArgument, "the ROI mask is empty");
  return cv::Mat(px, true).reshape(1, 1);
}

// The chain on a stereo pair with thresholds chosen from the left image's ROI.
using ThresholdRule = void (*)(const cv::Mat& grey, const ImageRoi& roi,
                               segmentation::BoundaryOptions* boundary);

Method automaticMethod(const std::string& name, pipeline::ChainOptions base, ThresholdRule rule) {
  base.check();
  Method m;
  m.name = name;
  m.run = [base, rule](const cv::Mat& left, const cv::Mat& right,
                       const camera::StereoCalibration& calib, MethodInfo* info) {
    pipeline::ChainOptions o = base;
    const cv::Mat grey = segmentation::toGrey(left);
    std::optional<roi::MarkerDetection> marker;
    const ImageRoi roi = pipeline::findRoi(grey, std::nullopt, o, &marker);
    rule(grey, roi, &o.boundary);
    if (info) *info = {o.boundary.canny_high, o.boundary.low_ratio, o.boundary.hough_threshold, 0};
    return pipeline::recognizeStereo(left, right, calib, std::nullopt, o);
  };
  return m;
}

}  // namespace

double roiMedian(const cv::Mat& grey, const ImageRoi& roi) {
  const cv::Mat px = roiPixels(grey, roi);
  int hist[256] = {0};
  for (int i = 0; i < px.cols; ++i) ++hist[px.at<uchar>(0, i)];
  // The lower median: the smallest level with at least half of the pixels at or below it.
  const int half = (px.cols + 1) / 2;
  int below = 0;
  for (int v = 0; v < 256; ++v) {
    below += hist[v];
    if (below >= half) return v;
  }
  return 255;
}

double roiOtsu(const cv::Mat& grey, const ImageRoi& roi) {
  cv::Mat px = roiPixels(grey, roi), dst;
  return cv::threshold(px, dst, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
}

Method openLoopMethod(const pipeline::ChainOptions& base) {
  base.check();
  Method m;
  m.name = "open";
  m.run = [base](const cv::Mat& left, const cv::Mat& right, const camera::StereoCalibration& calib,
                 MethodInfo* info) {
    if (info)
      *info = {base.boundary.canny_high, base.boundary.low_ratio, base.boundary.hough_threshold, 0};
    return pipeline::recognizeStereo(left, right, calib, std::nullopt, base);
  };
  return m;
}

Method medianMethod(const pipeline::ChainOptions& base) {
  return automaticMethod(
      "median", base,
      [](const cv::Mat& grey, const ImageRoi& roi, segmentation::BoundaryOptions* b) {
        const double median = roiMedian(grey, roi);
        // A black ROI (median 0) would make every gradient an edge; one grey level is the floor.
        b->canny_high = std::max(1.0, 1.33 * median);
        b->low_ratio = 0.67 / 1.33;
      });
}

Method otsuMethod(const pipeline::ChainOptions& base) {
  return automaticMethod(
      "otsu", base, [](const cv::Mat& grey, const ImageRoi& roi, segmentation::BoundaryOptions* b) {
        b->canny_high = std::max(1.0, roiOtsu(grey, roi));
        b->low_ratio = 0.5;
      });
}

}  // namespace rovis::eval
