#pragma once
// Workers that compute, each in its own QThread: the recognition chain (with the closed loop)
// on the newest camera frame, and the quality surface on request.
#include <memory>
#include <optional>

#include <QObject>

#include "control/extremum_seeking.h"
#include "pipeline/recognition_chain.h"
#include "ui/device_workers.h"
#include "ui/frame_types.h"

namespace rovis::ui {

class ChainWorker : public QObject {
  Q_OBJECT
 public:
  ChainWorker(std::shared_ptr<FrameMailbox> box, const pipeline::ChainOptions& options);

 public slots:
  void processNewest();                      // takes the mailbox's frame, if any
  void setThresholds(int canny_high, int hough);  // manual; in closed loop: the next warm start
  void setClosedLoop(bool on);

 signals:
  void processed(const rovis::ui::ProcessedFrame& frame);
  void markerObservation(bool seen);

 private:
  std::shared_ptr<FrameMailbox> box_;
  pipeline::ChainOptions options_;
  control::QualityOptions quality_;
  control::ControllerOptions controller_;
  bool closed_loop_ = false;
  std::optional<cv::Point> warm_start_;
  double last_y_ = -1;  // the controller's y on the previous frame
  unsigned long long processed_ = 0;
};

class SurfaceWorker : public QObject {
  Q_OBJECT
 public:
  using QObject::QObject;

 public slots:
  void compute(const rovis::ui::SurfaceRequest& request);

 signals:
  void ready(const rovis::ui::SurfaceResult& result);
};

}  // namespace rovis::ui
