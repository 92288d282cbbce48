#pragma once
// The running rig: the camera, pan-tilt, chain and surface workers in their threads, and the
// glue in the GUI thread (stable book ids, rates, throttled surface requests). Widgets connect
// to its signals and call its slots; it never touches a widget. shutdown() (also on
// destruction) stops every thread: quit(); wait().
#include <deque>
#include <memory>
#include <vector>

#include <QElapsedTimer>
#include <QObject>
#include <QThread>

#include "drivers/capture_stereo_camera.h"
#include "drivers/marker_search.h"
#include "drivers/replay_stereo_camera.h"
#include "drivers/sim_stereo_camera.h"
#include "ui/book_tracker.h"
#include "ui/frame_mailbox.h"
#include "ui/frame_types.h"

namespace rovis::ui {

class CameraWorker;
class PanTiltWorker;
class ChainWorker;
class SurfaceWorker;

struct SessionOptions {
  drivers::SimCameraOptions camera;        // the simulated rig (the default device)
  // Not empty: replay recorded pairs from this folder instead (drivers/replay_stereo_camera.h);
  // the head then does not move the camera, and the marker search is off.
  std::string replay_dir;
  drivers::ReplayOptions replay;
  // Set: a live stereo camera instead (drivers/capture_stereo_camera.h) with the calibration in
  // capture_calibration; like a recording, the head does not move it.
  std::optional<drivers::CaptureOptions> capture;
  std::string capture_calibration;
  int camera_interval_ms = 50;             // camera frame period (20 fps)
  drivers::PanTiltLimits head;
  double head_pan_deg = 0, head_tilt_deg = -50;  // start pose
  drivers::MarkerSearchOptions search;
  pipeline::ChainOptions chain;            // thresholds: the manual start values
  bool closed_loop = false;
  // The surface's cost is mostly the Hough votes of the pixels that change between T_H columns,
  // which a coarser T_H step hardly reduces (about 1 s on one core at step 4): a background view
  // at low priority, refreshed at most every few seconds.
  control::SurfaceGrid surface_grid{0, 255, 4, 0, 100, 2};
  int surface_period_ms = 4000;            // at most one surface per period
  TrackerOptions tracker;
};
SessionOptions defaultSessionOptions();

// Frames per second over a sliding window.
class RateMeter {
 public:
  explicit RateMeter(double window_s = 3.0) : window_s_(window_s) { clock_.start(); }
  void tick();
  double rate() const;
  void reset() { ticks_.clear(); }

 private:
  double window_s_;
  QElapsedTimer clock_;
  std::deque<double> ticks_;
};

class RigSession : public QObject {
  Q_OBJECT
 public:
  // Throws rovis::Error when the replay folder or the live camera cannot be used (see
  // ReplayStereoCamera, CaptureStereoCamera, loadCalibration).
  explicit RigSession(const SessionOptions& options = defaultSessionOptions(),
                      QObject* parent = nullptr);
  // The simulated rig (the default device), not a recording or a live camera: only it has a
  // light, scenes and a head that moves the camera.
  bool simulated() const { return o_.replay_dir.empty() && !o_.capture; }
  ~RigSession() override;

  void start();
  void shutdown();
  int runningThreads() const;
  bool started() const { return started_; }

  const SessionOptions& options() const { return o_; }
  const ProcessedFrame& latest() const { return latest_; }
  const std::vector<TrackedBook>& books() const { return tracker_.books(); }
  double viewFps() const { return live_rate_.rate(); }     // live images shown per second
  double chainFps() const { return rate_.rate(); }        // processed pairs per second
  unsigned long long liveFrames() const { return live_frames_; }
  unsigned long long processedFrames() const { return latest_.processed_frames; }
  int thresholdsCannyHigh() const { return canny_high_; }
  int thresholdsHough() const { return hough_; }
  bool closedLoop() const { return closed_loop_; }
  double lux() const { return lux_; }
  quint64 sceneSeed() const { return seed_; }
  const drivers::PanTiltState& headState() const { return head_; }
  bool searching() const { return searching_; }

 public slots:
  void setThresholds(int canny_high, int hough);
  void setClosedLoop(bool on);
  void setLux(double lux);
  void reseed();                    // next scene
  void setSceneSeed(quint64 seed);
  void setHeadTarget(double pan_deg, double tilt_deg);
  void setAutoSearch(bool on);
  void setSurfaceEnabled(bool on);
  void resetRate() { rate_.reset(); }

 signals:
  // GUI thread only.
  void frameProcessed(const rovis::ui::ProcessedFrame& frame);
  void liveFrame(const rovis::drivers::StereoFrame& frame);  // newest camera pair
  void booksUpdated(const std::vector<rovis::ui::TrackedBook>& books, double timestamp_s);
  void surfaceReady(const rovis::ui::SurfaceResult& result);
  void headStateChanged(const rovis::drivers::PanTiltState& state);
  void searchChanged(bool searching);
  void thresholdsChanged(int canny_high, int hough);
  void message(const QString& text);  // for the log
  // To the workers (queued).
  void toChainThresholds(int canny_high, int hough);
  void toChainClosedLoop(bool on);
  void toCameraLux(double lux);
  void toCameraSeed(quint64 seed);
  void toHeadTarget(double pan_deg, double tilt_deg);
  void toHeadAutoSearch(bool on);
  void toSurface(const rovis::ui::SurfaceRequest& request);

 private slots:
  void onProcessed(const rovis::ui::ProcessedFrame& frame);
  void onSurface(const rovis::ui::SurfaceResult& result);
  void onLive();

 private:
  void maybeRequestSurface();

  SessionOptions o_;
  QThread camera_thread_, head_thread_, chain_thread_, surface_thread_;
  bool started_ = false, stopped_ = false;
  ProcessedFrame latest_;
  BookTracker tracker_;
  RateMeter rate_, live_rate_;
  std::shared_ptr<Mailbox<drivers::StereoFrame>> live_box_;
  unsigned long long live_frames_ = 0;
  int canny_high_, hough_;
  bool closed_loop_;
  double lux_;
  quint64 seed_;
  drivers::PanTiltState head_;
  bool searching_ = false;
  bool surface_enabled_ = true, surface_busy_ = false;
  QElapsedTimer since_surface_;
  unsigned long long surface_sequence_ = 0;
};

}  // namespace rovis::ui
