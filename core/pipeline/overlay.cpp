#include "pipeline/overlay.h"

#include <string>

#include <opencv2/imgproc.hpp>

namespace rovis::pipeline {
namespace {

std::vector<cv::Point> toPoints(const Quad& q) {
  std::vector<cv::Point> p;
  for (const auto& c : q) p.emplace_back(cv::Point(static_cast<int>(std::lround(c.x * 16)), static_cast<int>(std::lround(c.y * 16))));
  return p;
}

}  // namespace

cv::Mat drawOverlay(const cv::Mat& image, const ViewResult& v, const OverlayLayers& layers,
                    const std::vector<Quad>& books) {
  cv::Mat out;
  if (image.channels() == 1)
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  else
    out = image.clone();
  if (layers.edges && !v.segmentation.edges.empty()) {
    cv::Mat roi = out(v.roi.rect);
    roi.setTo(cv::Scalar(255, 255, 0), v.segmentation.edges);
  }
  if (layers.roi) {
    cv::rectangle(out, v.roi.rect, cv::Scalar(255, 160, 0), 2);
    if (v.marker) {
      std::vector<cv::Point> m;
      for (const auto& c : v.marker->corners) m.emplace_back(c);
      cv::polylines(out, m, true, cv::Scalar(0, 200, 255), 2);
    }
  }
  if (layers.lines) {
    const cv::Rect r = v.roi.rect;
    for (const auto& l : v.segmentation.lines) {
      const cv::Point2d f = l.foot(), d = l.direction();
      cv::Point a(f - d * 3000), b(f + d * 3000);
      if (cv::clipLine(r, a, b)) cv::line(out, a, b, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    }
  }
  if (layers.candidates)
    for (const auto& c : v.candidates)
      cv::polylines(out, toPoints(c.corners), true, cv::Scalar(200, 200, 200), 1, cv::LINE_AA, 4);
  if (layers.books) {
    int id = 0;
    for (const auto& q : books) {
      cv::polylines(out, toPoints(q), true, cv::Scalar(0, 255, 0), 2, cv::LINE_AA, 4);
      for (int k = 0; k < 4; ++k) {
        cv::circle(out, q[k], 5, cv::Scalar(255, 0, 0), 2, cv::LINE_AA);
        cv::putText(out, std::to_string(k + 1), q[k] + cv::Point2d(6, -6), cv::FONT_HERSHEY_SIMPLEX,
                    0.5, cv::Scalar(255, 0, 0), 1, cv::LINE_AA);
      }
      const cv::Point2d c = diagonalIntersection(q);
      cv::putText(out, "#" + std::to_string(id++), c, cv::FONT_HERSHEY_SIMPLEX, 0.8,
                  cv::Scalar(0, 255, 0), 2, cv::LINE_AA);
    }
  }
  return out;
}

}  // namespace rovis::pipeline
