#include "pipeline/working_scale.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "pipeline/recognition_chain.h"

namespace rovis::pipeline {

namespace {

cv::Point2d apply(const cv::Matx33d& H, const cv::Point2d& p) {
  const cv::Vec3d h = H * cv::Vec3d(p.x, p.y, 1.0);
  return {h[0] / h[2], h[1] / h[2]};
}

}  // namespace

WorkingScale::WorkingScale(cv::Size delivered, int working_width) : delivered_(delivered), working_(delivered) {
  if (delivered.width <= 0 || delivered.height <= 0)
    throw Error(ErrorCode::kBadImage, "empty image");
  if (working_width < 0) throw Error(ErrorCode::kBadArgument, "working width must be >= 0");
  if (working_width > 0 && working_width != delivered.width) {
    working_.width = working_width;
    working_.height = std::max(1, static_cast<int>(std::lround(static_cast<double>(delivered.height) *
                                                                working_width / delivered.width)));
    identity_ = false;
  }
  // cv::resize's own factors, so that A is exactly the map it applies.
  sx_ = static_cast<double>(working_.width) / delivered_.width;
  sy_ = static_cast<double>(working_.height) / delivered_.height;
  A_ = cv::Matx33d(sx_, 0, 0.5 * sx_ - 0.5, 0, sy_, 0.5 * sy_ - 0.5, 0, 0, 1);
  A_inv_ = A_.inv();
}

cv::Mat WorkingScale::image(const cv::Mat& delivered) const {
  if (delivered.size() != delivered_)
    throw Error(ErrorCode::kBadImage, "image is " + std::to_string(delivered.cols) + "x" +
                                          std::to_string(delivered.rows) + ", expected " +
                                          std::to_string(delivered_.width) + "x" +
                                          std::to_string(delivered_.height));
  if (identity_) return delivered;
  cv::Mat out;
  cv::resize(delivered, out, working_, 0, 0, sx_ < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

cv::Point2d WorkingScale::toWorking(const cv::Point2d& p) const { return apply(A_, p); }
cv::Point2d WorkingScale::toDelivered(const cv::Point2d& p) const { return apply(A_inv_, p); }

Quad WorkingScale::toDelivered(const Quad& q) const {
  Quad out;
  for (int i = 0; i < 4; ++i) out[i] = toDelivered(q[i]);
  return out;
}

namespace {

// Rectangles as pixel areas: a pixel's edges lie at integers, and resampling scales them (by
// sx, sy, or by their inverses when `back`); the result covers every pixel the rectangle touches.
cv::Rect scaleRect(const cv::Rect& r, double sx, double sy, bool back) {
  auto x = [&](double v) { return back ? v / sx : v * sx; };
  auto y = [&](double v) { return back ? v / sy : v * sy; };
  const int x0 = static_cast<int>(std::floor(x(r.x))), y0 = static_cast<int>(std::floor(y(r.y)));
  const int x1 = static_cast<int>(std::ceil(x(r.x + r.width)));
  const int y1 = static_cast<int>(std::ceil(y(r.y + r.height)));
  return cv::Rect(x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0));
}

}  // namespace

cv::Rect WorkingScale::toWorking(const cv::Rect& r) const {
  return identity_ ? r : scaleRect(r, sx_, sy_, false);
}

cv::Rect WorkingScale::toDelivered(const cv::Rect& r) const {
  return identity_ ? r : scaleRect(r, sx_, sy_, true) & cv::Rect(0, 0, delivered_.width, delivered_.height);
}

namespace {

// A mask over the rectangle `from` of one image resampled onto the rectangle `to` of the
// other, where `map` takes the second image's pixels to the first's (nearest neighbour).
cv::Mat resampleMask(const cv::Mat& mask, const cv::Rect& from, const cv::Rect& to, const cv::Matx33d& map) {
  if (mask.empty()) return {};
  // Rectangle-local: q_from = map (q_to + to.tl) - from.tl.
  const cv::Matx23d M(map(0, 0), map(0, 1), map(0, 0) * to.x + map(0, 1) * to.y + map(0, 2) - from.x,
                      map(1, 0), map(1, 1), map(1, 0) * to.x + map(1, 1) * to.y + map(1, 2) - from.y);
  cv::Mat out;
  cv::warpAffine(mask, out, cv::Mat(M), to.size(), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

}  // namespace

ImageRoi WorkingScale::toWorking(const ImageRoi& roi) const {
  if (identity_) return roi;
  ImageRoi out;
  out.rect = toWorking(roi.rect) & cv::Rect(0, 0, working_.width, working_.height);
  out.mask = resampleMask(roi.mask, roi.rect, out.rect, A_inv_);
  if (roi.image_from_desk) out.image_from_desk = A_ * *roi.image_from_desk;
  if (!roi.content.empty()) out.content = toWorking(roi.content) & cv::Rect(0, 0, working_.width, working_.height);
  return out;
}

ImageRoi WorkingScale::toDelivered(const ImageRoi& roi) const {
  if (identity_) return roi;
  ImageRoi out;
  out.rect = toDelivered(roi.rect);
  out.mask = resampleMask(roi.mask, roi.rect, out.rect, A_);
  if (roi.image_from_desk) out.image_from_desk = A_inv_ * *roi.image_from_desk;
  if (!roi.content.empty()) out.content = toDelivered(roi.content);
  return out;
}

camera::StereoCalibration WorkingScale::toWorking(const camera::StereoCalibration& c) const {
  if (identity_) return c;
  camera::StereoCalibration out = c;
  out.P_L = A_ * c.P_L;
  out.P_R = A_ * c.P_R;
  out.image_size = working_;
  if (out.lens_L) out.lens_L->K = A_ * c.lens_L->K;
  if (out.lens_R) out.lens_R->K = A_ * c.lens_R->K;
  return out;
}

segmentation::Line WorkingScale::toDelivered(const segmentation::Line& l) const {
  if (identity_) return l;
  // n . A(x) = rho with A(x) = S x + o  <=>  (S n) . x = rho - n . o; normalise S n.
  const cv::Point2d n = l.normal();
  const cv::Point2d o(A_(0, 2), A_(1, 2));
  const cv::Point2d sn(sx_ * n.x, sy_ * n.y);
  const double len = std::hypot(sn.x, sn.y);
  double theta = std::atan2(sn.y, sn.x), rho = (l.rho - n.dot(o)) / len;
  if (theta < 0) theta += CV_PI, rho = -rho;  // keep theta in [0, pi)
  if (theta >= CV_PI) theta -= CV_PI, rho = -rho;
  segmentation::Line out = l;
  out.rho = rho;
  out.theta = theta;
  return out;
}

void WorkingScale::toDelivered(ViewResult* v) const {
  if (identity_) return;
  const double area_factor = 1.0 / (sx_ * sy_);
  v->roi = toDelivered(v->roi);
  if (v->marker)
    for (auto& c : v->marker->corners) c = toDelivered(c);
  segmentation::Segmentation& s = v->segmentation;
  if (!s.edges.empty())
    s.edges = resampleMask(s.edges, s.roi.rect, v->roi.rect, A_);
  s.roi = v->roi;
  s.smoothed.release();
  s.dx.release();
  s.dy.release();
  v->line_support.reset();  // of the working image's lines
  for (auto& l : s.lines) l = toDelivered(l);
  auto candidate = [&](features::Candidate* c) {
    c->corners = toDelivered(c->corners);
    c->area_px *= area_factor;
  };
  for (auto& c : v->candidates) candidate(&c);
  for (auto* list : {&v->positives, &v->books})
    for (Book2D& b : *list) {
      b.corners = toDelivered(b.corners);
      candidate(&b.candidate);
    }
}

void WorkingScale::toDelivered(StereoResult* r) const {
  if (identity_) return;
  toDelivered(&r->left);
  toDelivered(&r->right);
  const double px = 2.0 / (sx_ + sy_);  // working pixel distances -> delivered ones
  for (Book3D& b : r->books) {
    b.corners_left = toDelivered(b.corners_left);
    b.corners_right = toDelivered(b.corners_right);
    b.epipolar_px *= px;
    b.reprojection_px *= px;
  }
  for (Quad& q : r->dropped_parts_left) q = toDelivered(q);
}

}  // namespace rovis::pipeline
