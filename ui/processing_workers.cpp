#include "ui/processing_workers.h"

#include <chrono>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "common/error.h"
#include "segmentation/boundary_segmentation.h"

namespace rovis::ui {
namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

void registerMetaTypes() {
  qRegisterMetaType<ProcessedFrame>();
  qRegisterMetaType<SurfaceRequest>();
  qRegisterMetaType<SurfaceResult>();
  qRegisterMetaType<FetchRequest>();
  qRegisterMetaType<drivers::PanTiltState>();
  qRegisterMetaType<drivers::StereoFrame>();
}

ChainWorker::ChainWorker(std::shared_ptr<FrameMailbox> box, const pipeline::ChainOptions& options)
    : box_(std::move(box)), options_(options) {
  options_.check();
}

void ChainWorker::setThresholds(int canny_high, int hough) {
  options_.boundary.canny_high = canny_high;
  options_.boundary.hough_threshold = hough;
  warm_start_ = cv::Point(canny_high, hough);
  last_y_ = -1;  // not the controller's: the next frame samples the range again
}

void ChainWorker::setClosedLoop(bool on) {
  closed_loop_ = on;
  warm_start_ = cv::Point(static_cast<int>(options_.boundary.canny_high),
                          options_.boundary.hough_threshold);
  last_y_ = -1;
}

void ChainWorker::processNewest() {
  std::optional<drivers::StereoFrame> f = box_->take();
  if (!f) return;
  const auto t0 = std::chrono::steady_clock::now();
  ProcessedFrame out;
  out.frame = std::move(*f);
  pipeline::ChainOptions o = options_;
  try {
    if (closed_loop_) {
      // As decoded: the closed loop finds the thresholds for JPEG's soft colour borders itself
      // (segmentation::BoundaryOptions::jpeg_chroma, eval/closed_loop_method.cpp).
      o.boundary.jpeg_chroma = false;
      // The marker in the left view gives the controller its ROI; without it, the desk
      // measured in the stereo pair does (as the chain below finds it).
      const pipeline::WorkingView w = [&] {
        try {
          return pipeline::workingView(out.frame.left, std::nullopt, o);
        } catch (const Error& e) {
          if (e.code() != ErrorCode::kNotFound) throw;
          return pipeline::stereoWorkingView(out.frame.left, out.frame.right,
                                             out.frame.calibration, std::nullopt, o);
        }
      }();
      control::ControllerOptions co = controller_;
      co.warm_reference_y = warm_start_ ? last_y_ : -1.0;  // steady scene: local search only
      const control::ControllerResult c = control::tuneThresholds(
          w.image, w.roi, o.boundary, warm_start_, quality_, co);
      last_y_ = c.y;
      o.boundary.canny_high = c.canny_high;
      o.boundary.hough_threshold = c.hough;
      options_.boundary.canny_high = o.boundary.canny_high;  // the manual values follow the controller
      options_.boundary.hough_threshold = o.boundary.hough_threshold;
      warm_start_ = cv::Point(c.canny_high, c.hough);
      out.controller = {true, c.y, c.evaluations, c.converged, c.path};
    }
    out.result = std::make_shared<const pipeline::StereoResult>(pipeline::recognizeStereo(
        out.frame.left, out.frame.right, out.frame.calibration, std::nullopt, o));
    out.marker_seen = out.result->left.marker.has_value();
    // The desk found without the marker ends a search as well: the ROI is there.
    out.desk_from_stereo = out.result->desk_source == pipeline::DeskSource::kStereo;
  } catch (const Error& e) {
    out.error = e.what();
    out.marker_seen = e.code() != ErrorCode::kNotFound;
  } catch (const std::exception& e) {  // OpenCV asserts: report, keep running
    out.error = e.what();
  }
  out.canny_high = static_cast<int>(o.boundary.canny_high);
  out.hough = o.boundary.hough_threshold;
  out.process_ms = msSince(t0);
  out.dropped_frames = box_->dropped();
  out.processed_frames = ++processed_;
  emit markerObservation(out.marker_seen || out.desk_from_stereo);
  emit processed(out);
}

void SurfaceWorker::compute(const SurfaceRequest& request) {
#ifdef __linux__
  // A background view: on 2 cores it must not take time from the chain. QThread priorities do
  // nothing under SCHED_OTHER; a per-thread nice value does.
  static thread_local bool niced = [] {
    return setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 5) == 0;
  }();
  (void)niced;
#endif
  const auto t0 = std::chrono::steady_clock::now();
  SurfaceResult r;
  r.sequence = request.sequence;
  try {
    const pipeline::WorkingScale ws(request.image.size(), request.working_width_px);
    const control::SurfaceInput in =
        control::surfaceInput(ws.image(request.image), ws.toWorking(request.roi), request.boundary);
    r.surface = control::fastSurface(in, request.grid);
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  r.compute_ms = msSince(t0);
  emit ready(r);
}

}  // namespace rovis::ui
