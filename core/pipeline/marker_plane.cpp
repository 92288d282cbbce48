#include "pipeline/marker_plane.h"

#include <vector>

#include <opencv2/imgproc.hpp>

#include "camera/triangulation.h"
#include "stereo/cover_plane.h"

namespace rovis::pipeline {

namespace {

// Whether more than `fraction` of the view's marker (its quad grown by 20 % about its centre:
// the white cells and the paper around) is at 250 grey levels or more: over-exposed.
bool markerClipped(const ViewResult& v, const cv::Mat& grey, double fraction) {
  if (!v.marker || !(fraction <= 1)) return false;
  cv::Point2d c(0, 0);
  for (const auto& p : v.marker->corners) c += p * 0.25;
  std::vector<cv::Point> poly;
  for (const auto& p : v.marker->corners) {
    const cv::Point2d q = c + (p - c) * 1.2;
    poly.emplace_back(cvRound(q.x), cvRound(q.y));
  }
  const cv::Rect box = cv::boundingRect(poly) & cv::Rect(0, 0, grey.cols, grey.rows);
  if (box.empty()) return false;
  for (auto& p : poly) p -= box.tl();
  cv::Mat mask = cv::Mat::zeros(box.size(), CV_8U);
  cv::fillConvexPoly(mask, poly, cv::Scalar(255));
  const int total = cv::countNonZero(mask);
  return total > 0 && cv::countNonZero((grey(box) >= 250) & mask) > fraction * total;
}

}  // namespace

std::optional<stereo::Plane> markerDeskPlane(const ViewResult& l, const ViewResult& r,
                                             const camera::StereoCalibration& calib,
                                             const cv::Mat& grey_L, const cv::Mat& grey_R,
                                             const ChainOptions& o) {
  if (!l.marker || !r.marker) return std::nullopt;
  const auto il = calib.undistortLeft({l.marker->corners.begin(), l.marker->corners.end()});
  auto ir = calib.undistortRight({r.marker->corners.begin(), r.marker->corners.end()});
  const cv::Vec3d viewpoint = camera::StereoCalibration::cameraCentre(calib.P_L);
  auto plane = [&]() -> std::optional<stereo::Plane> {
    std::vector<cv::Vec3d> pts;
    for (int i = 0; i < 4; ++i) {
      const auto t = camera::triangulate(calib.P_L, calib.P_R, il[i], ir[i]);
      if (!t.in_front || t.reprojection_px > 3.0) return std::nullopt;
      pts.push_back(t.X);
    }
    return stereo::fitPlane(pts, viewpoint);
  };
  const std::optional<stereo::Plane> corners = plane();
  if (!corners) return corners;
  if (!o.correlate_marker_plane && !(markerClipped(l, grey_L, o.correlate_marker_clipped) ||
                                     markerClipped(r, grey_R, o.correlate_marker_clipped)))
    return corners;
  // The marker's plane from its whole pattern: the right corners carried over by the plane
  // that correlates the marker's interior best between the views (as a cover's,
  // stereo/cover_plane.h), when it does better than the corners' own.
  const Quad ql = {il[0], il[1], il[2], il[3]}, qr = {ir[0], ir[1], ir[2], ir[3]};
  const auto cp = stereo::refineCoverPlane(calib, grey_L, grey_R, ql, qr, o.cover_plane);
  if (!cp) return corners;
  ir.assign(cp->ideal_right.begin(), cp->ideal_right.end());
  const std::optional<stereo::Plane> correlated = plane();
  return correlated ? correlated : corners;
}

}  // namespace rovis::pipeline
