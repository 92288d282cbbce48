#include "roi/marker_roi.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace rovis::roi {
namespace {

cv::Matx33d markerHomography(const MarkerDetection& m, double side) {
  const std::vector<cv::Point2f> uv = {{0, 0},
                                       {static_cast<float>(side), 0},
                                       {static_cast<float>(side), static_cast<float>(side)},
                                       {0, static_cast<float>(side)}};
  std::vector<cv::Point2f> px;
  for (const auto& p : m.corners) px.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  return cv::Matx33d(cv::getPerspectiveTransform(uv, px));
}

cv::Point2d apply(const cv::Matx33d& H, const cv::Point2d& p) {
  const cv::Vec3d h = H * cv::Vec3d(p.x, p.y, 1.0);
  return {h[0] / h[2], h[1] / h[2]};
}

}  // namespace

namespace {

// window_px > 0: ArUco's adaptive threshold with that one window instead of its three (3, 13
// and 23 px).
std::optional<MarkerDetection> detectAt(const cv::Mat& grey, int marker_id, int window_px = 0) {
  const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  if (window_px > 0) params->adaptiveThreshWinSizeMin = params->adaptiveThreshWinSizeMax = window_px;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, dict, corners, ids, params);
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] != marker_id) continue;
    MarkerDetection m;
    m.id = ids[i];
    for (int k = 0; k < 4; ++k) m.corners[k] = corners[i][k];
    return m;
  }
  return std::nullopt;
}

// detectAt at full resolution in a window around `corners` (image pixels): their bounding box
// grown by half its larger side and margin_px, clipped to the image; corners in image pixels.
std::optional<MarkerDetection> detectAround(const cv::Mat& grey, int marker_id,
                                            const std::array<cv::Point2d, 4>& corners,
                                            int margin_px) {
  std::vector<cv::Point> pts;
  for (const cv::Point2d& c : corners)
    pts.emplace_back(static_cast<int>(c.x), static_cast<int>(c.y));
  cv::Rect box = cv::boundingRect(pts);
  const int pad = std::max(box.width, box.height) / 2 + margin_px;
  box = (box + cv::Size(2 * pad, 2 * pad) - cv::Point(pad, pad)) &
        cv::Rect(0, 0, grey.cols, grey.rows);
  if (box.width < 16 || box.height < 16) return std::nullopt;
  std::optional<MarkerDetection> m = detectAt(grey(box), marker_id);
  if (m)
    for (auto& c : m->corners) c += cv::Point2d(box.tl());
  return m;
}

}  // namespace

std::optional<MarkerDetection> detectMarker(const cv::Mat& grey, int marker_id) {
  if (grey.empty() || grey.type() != CV_8UC1)
    throw Error(ErrorCode::kBadImage, "marker detection needs an 8-bit grey image");
  // Find the marker at half resolution (a quarter of the work), then detect it again at full
  // resolution in a window around it. Fall back to full resolution for markers too small for
  // that, and to coarser levels for markers too large for ArUco's adaptive threshold (its
  // largest window is narrower than their black cells; seen on 2048-pixel renders): their
  // corners are refined on the full image.
  // Levels are made when first needed: most images are done at level 1.
  std::vector<cv::Mat> pyramid{grey};
  auto level = [&](size_t l) -> const cv::Mat* {
    while (pyramid.size() <= l) {
      const cv::Mat& last = pyramid.back();
      if (pyramid.size() >= 4 || last.cols < 512 || last.rows < 384) return nullptr;
      cv::Mat next;
      cv::pyrDown(last, next);
      pyramid.push_back(next);
    }
    return &pyramid[l];
  };
  std::vector<size_t> order;
  if (grey.cols >= 800) order.push_back(1);
  order.push_back(0);
  for (size_t l = 2; l < 4; ++l) order.push_back(l);
  for (size_t l : order) {
    const cv::Mat* img = level(l);
    if (!img) continue;
    // At half resolution first with the middle window alone, which suits the cells of markers
    // of the size that level is for (cells of 5-12 px there); the full set where that fails.
    std::optional<MarkerDetection> m;
    if (l == 1) m = detectAt(*img, marker_id, 13);
    if (!m) m = detectAt(*img, marker_id);
    if (!m) continue;
    if (l == 0) return m;
    const double f = static_cast<double>(1 << l);  // pyrDown: level pixel i sits at 2^l i
    std::array<cv::Point2d, 4> at_full;
    for (int k = 0; k < 4; ++k) at_full[k] = f * m->corners[k];
    if (auto full = detectAround(grey, marker_id, at_full, 8)) return full;
    std::vector<cv::Point2f> px;
    for (auto& c : m->corners) px.emplace_back(static_cast<float>(f * c.x), static_cast<float>(f * c.y));
    const int win = static_cast<int>(2 * f + 1);
    cv::cornerSubPix(grey, px, cv::Size(win, win), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
    for (int k = 0; k < 4; ++k) m->corners[k] = px[k];
    return m;
  }
  return std::nullopt;
}

std::optional<std::array<cv::Point2d, 4>> markerInRightView(const MarkerDetection& left,
                                                            const camera::StereoCalibration& calib,
                                                            double side_m) {
  if (!(side_m > 0) || !std::isfinite(side_m)) return std::nullopt;
  // Both cameras as K [R | t] (decompose takes P up to its scale, also a negative one).
  const camera::CameraPose L = camera::StereoCalibration::decompose(calib.P_L);
  const camera::CameraPose R = camera::StereoCalibration::decompose(calib.P_R);
  const std::vector<cv::Point2d> ideal = calib.undistortLeft({left.corners.begin(), left.corners.end()});
  const std::vector<cv::Point3d> square = {{0, 0, 0}, {side_m, 0, 0}, {side_m, side_m, 0}, {0, side_m, 0}};
  cv::Vec3d rvec, tvec;
  try {
    if (!cv::solvePnP(square, ideal, cv::Mat(L.K), cv::noArray(), rvec, tvec)) return std::nullopt;
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  cv::Matx33d Rm;
  cv::Rodrigues(rvec, Rm);
  std::vector<cv::Point2d> right;
  for (const cv::Point3d& p : square) {
    // Left camera frame (X_cam = R X + t) to world, then in front of the right camera.
    const cv::Vec3d X = L.R.t() * (Rm * cv::Vec3d(p.x, p.y, p.z) + tvec - L.t);
    if (!((R.R * X + R.t)[2] > 0)) return std::nullopt;
    const cv::Point2d x = camera::StereoCalibration::project(calib.P_R, X);
    if (!std::isfinite(x.x) || !std::isfinite(x.y)) return std::nullopt;
    right.push_back(x);
  }
  const std::vector<cv::Point2d> delivered = calib.distortRight(right);
  return std::array<cv::Point2d, 4>{delivered[0], delivered[1], delivered[2], delivered[3]};
}

std::optional<MarkerDetection> detectMarkerNear(const cv::Mat& grey, int marker_id,
                                                const std::array<cv::Point2d, 4>& expected) {
  if (grey.empty() || grey.type() != CV_8UC1)
    throw Error(ErrorCode::kBadImage, "marker detection needs an 8-bit grey image");
  bool usable = true;
  for (const cv::Point2d& c : expected)
    usable = usable && std::isfinite(c.x) && std::isfinite(c.y) && std::abs(c.x) < 1e6 &&
             std::abs(c.y) < 1e6;
  if (usable)
    if (auto m = detectAround(grey, marker_id, expected, 12)) return m;
  return detectMarker(grey, marker_id);
}

std::array<cv::Point2d, 4> deskPolygon(const MarkerDetection& m, const DeskGeometry& g) {
  const cv::Matx33d H = markerHomography(m, g.marker_size_m);
  std::array<cv::Point2d, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = apply(H, g.desk_corners_uv[i]);
  return out;
}

ImageRoi polygonRoi(const std::vector<cv::Point2d>& polygon, const cv::Size& size,
                    double margin_px, double margin_of_diagonal) {
  std::vector<cv::Point> poly;
  for (const auto& p : polygon) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > 1e6 || std::abs(p.y) > 1e6)
      throw Error(ErrorCode::kNotFound, "the desk polygon does not project into the image");
    poly.emplace_back(cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))));
  }
  const int n = static_cast<int>(polygon.size());
  if (n < 3) throw Error(ErrorCode::kNotFound, "the desk polygon has fewer than 3 corners");
  const cv::Rect image(0, 0, size.width, size.height);
  // Its diagonal: the longest from a corner to the one half-way round (a quadrilateral's two).
  double diag = 0;
  for (int i = 0; i < n; ++i) diag = std::max(diag, cv::norm(polygon[i] - polygon[(i + n / 2) % n]));
  const int margin = static_cast<int>(std::ceil(margin_px + margin_of_diagonal * std::min(diag, 1e5)));
  cv::Rect rect = cv::boundingRect(poly);
  rect = (rect + cv::Size(2 * margin, 2 * margin) - cv::Point(margin, margin)) & image;
  if (rect.width < 16 || rect.height < 16)
    throw Error(ErrorCode::kNotFound, "the desk is not in view");
  ImageRoi roi;
  roi.rect = rect;
  roi.mask = cv::Mat::zeros(rect.size(), CV_8U);
  // The desk polygon grown by the margin: every edge moved outwards, neighbouring edges
  // intersected (a mitre join; the polygon is convex).
  std::vector<cv::Point2d> grown = polygon;
  {
    double sa = 0;
    for (int i = 0; i < n; ++i)
      sa += polygon[i].x * polygon[(i + 1) % n].y - polygon[(i + 1) % n].x * polygon[i].y;
    const double orient = sa >= 0 ? 1.0 : -1.0;  // outward normal side
    std::vector<cv::Vec3d> edge(n);
    for (int i = 0; i < n; ++i) {
      const cv::Point2d a = polygon[i], b = polygon[(i + 1) % n];
      cv::Point2d nv(b.y - a.y, a.x - b.x);  // right-hand normal
      nv *= orient / std::max(1e-12, cv::norm(nv));
      const cv::Point2d a2 = a + nv * margin, b2 = b + nv * margin;
      edge[i] = cv::Vec3d(a2.x, a2.y, 1).cross(cv::Vec3d(b2.x, b2.y, 1));
    }
    for (int i = 0; i < n; ++i) {
      const cv::Vec3d h = edge[(i + n - 1) % n].cross(edge[i]);
      if (std::abs(h[2]) > 1e-12) grown[i] = {h[0] / h[2], h[1] / h[2]};
    }
  }
  std::vector<cv::Point> local;
  for (const auto& p : grown)
    local.emplace_back(static_cast<int>(std::lround(p.x - rect.x)), static_cast<int>(std::lround(p.y - rect.y)));
  cv::fillConvexPoly(roi.mask, local, 255, cv::LINE_8);
  if (cv::countNonZero(roi.mask) < 256) throw Error(ErrorCode::kNotFound, "the desk is not in view");
  return roi;
}

ImageRoi deskRoi(const MarkerDetection& m, const DeskGeometry& g, const cv::Size& size,
                 double margin_px) {
  g.check();
  const auto desk = deskPolygon(m, g);
  // The desk corners are extrapolated from a small marker: a tenth of a pixel of corner noise
  // moves a corner ten marker sides away by a few pixels. Grow the polygon by the fixed margin
  // plus 3 % of its diagonal so that books at the desk's far edge stay inside.
  ImageRoi roi = polygonRoi({desk.begin(), desk.end()}, size, margin_px, 0.03);
  const cv::Rect& rect = roi.rect;
  // Cut out the marker and the paper it is printed on.
  const cv::Matx33d H = markerHomography(m, g.marker_size_m);
  const double s = g.marker_size_m, h = 0.5 * s * g.marker_exclusion_scale;
  const cv::Point2d c(0.5 * s, 0.5 * s);
  std::vector<cv::Point> cut;
  for (const cv::Point2d& d : {cv::Point2d(-h, -h), cv::Point2d(h, -h), cv::Point2d(h, h), cv::Point2d(-h, h)}) {
    const cv::Point2d p = apply(H, c + d) - cv::Point2d(rect.tl());
    cut.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  }
  cv::fillConvexPoly(roi.mask, cut, 0, cv::LINE_8);
  if (cv::countNonZero(roi.mask) < 256) throw Error(ErrorCode::kNotFound, "the desk is not in view");
  roi.image_from_desk = H;
  return roi;
}

ImageRoi explicitRoi(const cv::Rect& rect, const cv::Size& size) {
  const cv::Rect image(0, 0, size.width, size.height);
  if (rect.width < 16 || rect.height < 16)
    throw Error(ErrorCode::kBadArgument, "ROI must be at least 16x16 pixels");
  if ((rect & image) != rect)
    throw Error(ErrorCode::kBadArgument,
                "ROI " + std::to_string(rect.x) + "," + std::to_string(rect.y) + "," +
                    std::to_string(rect.width) + "," + std::to_string(rect.height) +
                    " lies outside the " + std::to_string(size.width) + "x" +
                    std::to_string(size.height) + " image");
  ImageRoi roi;
  roi.rect = rect;
  return roi;
}

}  // namespace rovis::roi
