#pragma once
// Workers that own the devices, each living in its own QThread (moveToThread). They talk to the
// rest only by queued signals with value types and by the frame mailbox; they never touch a
// widget.
#include <memory>

#include <QObject>
#include <QString>
#include <QTimer>

#include "drivers/marker_search.h"
#include "drivers/pan_tilt.h"
#include "drivers/stereo_camera.h"
#include "ui/frame_mailbox.h"

namespace rovis::ui {

using FrameMailbox = Mailbox<drivers::StereoFrame>;

// Grabs stereo pairs on a timer and posts each one into the mailbox.
class CameraWorker : public QObject {
  Q_OBJECT
 public:
  // Every frame goes to the chain's mailbox and to the live view's (both newest-wins).
  CameraWorker(std::unique_ptr<drivers::StereoCamera> camera, std::shared_ptr<FrameMailbox> box,
               std::shared_ptr<FrameMailbox> live, int interval_ms);
  ~CameraWorker() override;

 public slots:
  void start();
  void stop();
  void setLux(double lux);             // simulated rig only
  void setSceneSeed(quint64 seed);     // simulated rig only

 signals:
  void frameAvailable();  // the chain's mailbox was empty and now has a frame
  void liveAvailable();   // the same for the live view's mailbox
  void grabbed(double grab_ms);
  void deviceError(const QString& message);
  void sceneChanged(quint64 seed);

 private:
  void grabOne();
  std::unique_ptr<drivers::StereoCamera> camera_;
  std::shared_ptr<FrameMailbox> box_, live_;
  QTimer* timer_;
  bool faulty_ = false;
};

// Polls the head, forwards targets, and runs the marker search from the chain's observations.
class PanTiltWorker : public QObject {
  Q_OBJECT
 public:
  PanTiltWorker(std::shared_ptr<drivers::PanTilt> head,
                const drivers::MarkerSearchOptions& search = {});
  ~PanTiltWorker() override;

 public slots:
  void start();
  void stop();
  void setTarget(double pan_deg, double tilt_deg);  // manual: ends a search
  void setAutoSearch(bool on);
  void markerObservation(bool seen);                // one processed frame

 signals:
  void stateChanged(const rovis::drivers::PanTiltState& state);
  void searchChanged(bool searching, int waypoint);
  void deviceError(const QString& message);

 private:
  void poll();
  void command(const std::optional<cv::Point2d>& target);
  std::shared_ptr<drivers::PanTilt> head_;
  drivers::MarkerSearch search_;
  drivers::Clock clock_ = drivers::steadyClock();
  drivers::PanTiltState last_;
  QTimer* timer_;
  bool auto_search_ = true;
  bool was_searching_ = false;
};

}  // namespace rovis::ui
