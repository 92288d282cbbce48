#include "eval/closed_loop_method.h"

#include "eval/evaluation_report.h"

namespace rovis::eval {

Method closedLoopMethod(const pipeline::ChainOptions& base, const control::QualityOptions& quality,
                        const control::ControllerOptions& controller) {
  Method m;
  m.name = kClosedLoopName;
  m.run = [base, quality, controller](const cv::Mat& left, const cv::Mat& right,
                                      const camera::StereoCalibration& calib, MethodInfo* info) {
    pipeline::ChainOptions o = base;
    // The closed loop works on the images as decoded (BoundaryOptions::jpeg_chroma): it finds
    // the thresholds for a JPEG's soft colour borders itself, and the sharpened chroma's noise
    // misled it (VTK renders at JPEG 90: 259 / 21 found / false without, 244 / 30 with).
    o.boundary.jpeg_chroma = false;
    const pipeline::WorkingView w = pipeline::workingView(left, std::nullopt, o);
    const control::ControllerResult c =
        control::tuneThresholds(w.image, w.roi, o.boundary, std::nullopt, quality, controller);
    o.boundary.canny_high = c.canny_high;
    o.boundary.hough_threshold = c.hough;
    if (info) {
      info->canny_high = c.canny_high;
      info->low_ratio = o.boundary.low_ratio;
      info->hough = c.hough;
      info->evaluations = c.evaluations;
    }
    return pipeline::recognizeStereo(left, right, calib, std::nullopt, o);
  };
  return m;
}

}  // namespace rovis::eval
