#include "stereo/height_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace rovis::stereo {

void HeightMapOptions::check() const {
  if (!(min_texture >= 0)) throw Error(ErrorCode::kBadArgument, "height map: min_texture must be >= 0");
  if (working_width_px < 64)
    throw Error(ErrorCode::kBadArgument, "height map: working width must be at least 64 px");
  if (block_px < 3 || block_px % 2 == 0)
    throw Error(ErrorCode::kBadArgument, "height map: block size must be odd and at least 3");
  if (!(max_height_m > min_height_m) || !std::isfinite(min_height_m) || !std::isfinite(max_height_m))
    throw Error(ErrorCode::kBadArgument, "height map: the height range must be finite and not empty");
}

namespace {

cv::Point2d apply(const cv::Matx33d& H, const cv::Point2d& p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

}  // namespace

HeightMap::HeightMap(const cv::Mat& grey_L, const cv::Mat& grey_R,
                     const camera::StereoCalibration& calib, const Plane& desk,
                     const cv::Rect& left_region, const HeightMapOptions& o)
    : calib_(calib), desk_(desk), block_px_(o.block_px) {
  o.check();
  pair_ = camera::rectifyPair(grey_L, grey_R, calib, o.working_width_px);
  // The region's border in rectified pixels (sampled: rectification bends straight lines when
  // the lens distorts), and the disparities of the lowest and highest surfaces searched there.
  const cv::Rect roi = left_region & cv::Rect(cv::Point(0, 0), calib.image_size);
  if (roi.empty()) throw Error(ErrorCode::kBadArgument, "height map: the region is outside the image");
  std::vector<cv::Point2d> border;
  const int n = 8;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double x = roi.x + t * (roi.width - 1), y = roi.y + t * (roi.height - 1);
    border.emplace_back(x, roi.y);
    border.emplace_back(x, roi.y + roi.height - 1);
    border.emplace_back(roi.x, y);
    border.emplace_back(roi.x + roi.width - 1, y);
  }
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, d0 = 1e300, d1 = -1e300;
  bool planes_seen = true;
  for (const cv::Point2d& p : calib.undistortLeft(border)) {
    const cv::Point2d q = apply(pair_.ideal_to_rect, p);
    x0 = std::min(x0, q.x);
    x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y);
    y1 = std::max(y1, q.y);
    for (const double h : {o.min_height_m, o.max_height_m}) {
      const double d = pair_.planeDisparity(q.x, q.y, desk.n, desk.d + h);
      if (!(d > 0)) planes_seen = false;
      d0 = std::min(d0, d);
      d1 = std::max(d1, d);
    }
  }
  // Without both surfaces in front of the camera everywhere (a desk seen nearly edge-on), the
  // whole range from 0.3 m on.
  if (!planes_seen) d0 = 0, d1 = pair_.fb / 0.3;
  const int pad = o.block_px + 2;
  const cv::Point tl(static_cast<int>(std::floor(x0)) - pad, static_cast<int>(std::floor(y0)) - pad);
  const cv::Point br(static_cast<int>(std::ceil(x1)) + pad + 1, static_cast<int>(std::ceil(y1)) + pad + 1);
  region_ = cv::Rect(tl, br) & cv::Rect(cv::Point(0, 0), pair_.size);
  disparity_ = camera::semiGlobalDisparities(pair_, std::max(0.0, d0 - 2.0), d1 + 2.0, o.block_px,
                                             region_.empty() ? cv::Rect(0, 0, 1, 1) : region_);
  if (o.min_texture > 0 && !region_.empty()) {
    cv::Mat dx, texture;
    cv::Sobel(pair_.left(region_), dx, CV_32F, 1, 0, 1);  // I(x + 1) - I(x - 1)
    cv::boxFilter(cv::abs(dx) * 0.5, texture, CV_32F, cv::Size(o.block_px, o.block_px));
    cv::Mat d = disparity_(region_);
    d.setTo(std::numeric_limits<float>::quiet_NaN(), texture < o.min_texture);
  }
}

std::vector<float> HeightMap::heightsAt(const std::vector<cv::Point2d>& left_px) const {
  std::vector<float> out(left_px.size(), std::numeric_limits<float>::quiet_NaN());
  const std::vector<cv::Point2d> ideal = calib_.undistortLeft(left_px);
  for (size_t i = 0; i < ideal.size(); ++i) {
    const cv::Point2d q = apply(pair_.ideal_to_rect, ideal[i]);
    const int x = static_cast<int>(std::lround(q.x)), y = static_cast<int>(std::lround(q.y));
    if (!region_.contains(cv::Point(x, y))) continue;
    const float d = disparity_.at<float>(y, x);
    if (!(d > 0)) continue;
    out[i] = static_cast<float>(desk_.signedDistance(pair_.world(q.x, q.y, d)));
  }
  return out;
}

double HeightMap::matchedFraction() const {
  if (region_.empty()) return 0;
  const cv::Mat band = disparity_(region_);
  return static_cast<double>(cv::countNonZero(band == band)) / static_cast<double>(band.total());
}

}  // namespace rovis::stereo
