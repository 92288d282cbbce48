#include "ui/rig_session.h"

#include "drivers/sim_pan_tilt.h"
#include "ui/device_workers.h"
#include "ui/processing_workers.h"

namespace rovis::ui {

SessionOptions defaultSessionOptions() {
  SessionOptions o;
  o.chain.desk = sim::deskGeometry(o.camera.scene.desk);
  return o;
}

void RateMeter::tick() {
  const double t = clock_.nsecsElapsed() * 1e-9;
  ticks_.push_back(t);
  while (!ticks_.empty() && ticks_.front() < t - window_s_) ticks_.pop_front();
}

double RateMeter::rate() const {
  if (ticks_.size() < 2) return 0;
  const double now = clock_.nsecsElapsed() * 1e-9;
  if (now - ticks_.back() > window_s_) return 0;
  return (ticks_.size() - 1) / (ticks_.back() - ticks_.front());
}

RigSession::RigSession(const SessionOptions& options, QObject* parent)
    : QObject(parent),
      o_(options),
      tracker_(options.tracker),
      canny_high_(static_cast<int>(options.chain.boundary.canny_high)),
      hough_(options.chain.boundary.hough_threshold),
      closed_loop_(options.closed_loop),
      lux_(options.camera.light.lux),
      seed_(options.camera.scene_seed) {
  registerMetaTypes();
  camera_thread_.setObjectName("rovis camera");
  head_thread_.setObjectName("rovis pan-tilt");
  chain_thread_.setObjectName("rovis chain");
  surface_thread_.setObjectName("rovis surface");

  auto head = std::make_shared<drivers::SimPanTilt>(o_.head, o_.head_pan_deg, o_.head_tilt_deg);
  auto box = std::make_shared<FrameMailbox>();
  live_box_ = std::make_shared<FrameMailbox>();
  std::unique_ptr<drivers::StereoCamera> device;
  if (o_.capture)
    device = std::make_unique<drivers::CaptureStereoCamera>(*o_.capture,
                                                            camera::loadCalibration(o_.capture_calibration));
  else if (!o_.replay_dir.empty())
    device = std::make_unique<drivers::ReplayStereoCamera>(o_.replay_dir, o_.replay);
  else
    device = std::make_unique<drivers::SimStereoCamera>(o_.camera, head);
  auto* camera = new CameraWorker(std::move(device), box, live_box_, o_.camera_interval_ms);
  auto* pan_tilt = new PanTiltWorker(head, o_.search);
  auto* chain = new ChainWorker(box, o_.chain);
  auto* surface = new SurfaceWorker;
  const std::pair<QObject*, QThread*> placement[] = {{camera, &camera_thread_},
                                                     {pan_tilt, &head_thread_},
                                                     {chain, &chain_thread_},
                                                     {surface, &surface_thread_}};
  for (auto [worker, thread] : placement) {
    worker->moveToThread(thread);
    connect(thread, &QThread::finished, worker, &QObject::deleteLater);
  }
  constexpr auto q = Qt::QueuedConnection;
  connect(&camera_thread_, &QThread::started, camera, &CameraWorker::start);
  connect(&head_thread_, &QThread::started, pan_tilt, &PanTiltWorker::start);
  // Devices -> chain -> GUI.
  connect(camera, &CameraWorker::frameAvailable, chain, &ChainWorker::processNewest, q);
  connect(chain, &ChainWorker::processed, this, &RigSession::onProcessed, q);
  connect(camera, &CameraWorker::liveAvailable, this, &RigSession::onLive, q);
  connect(chain, &ChainWorker::markerObservation, pan_tilt, &PanTiltWorker::markerObservation, q);
  connect(surface, &SurfaceWorker::ready, this, &RigSession::onSurface, q);
  connect(pan_tilt, &PanTiltWorker::stateChanged, this,
          [this](const drivers::PanTiltState& s) {
            head_ = s;
            emit headStateChanged(s);
          }, q);
  connect(pan_tilt, &PanTiltWorker::searchChanged, this,
          [this](bool searching, int waypoint) {
            if (searching != searching_)
              emit message(searching ? tr("Desk marker out of view: searching with the head")
                                     : tr("Desk marker found"));
            searching_ = searching;
            emit searchChanged(searching);
          }, q);
  for (auto* w : {static_cast<QObject*>(camera), static_cast<QObject*>(pan_tilt)}) {
    if (auto* c = qobject_cast<CameraWorker*>(w))
      connect(c, &CameraWorker::deviceError, this, &RigSession::message, q);
    if (auto* p = qobject_cast<PanTiltWorker*>(w))
      connect(p, &PanTiltWorker::deviceError, this, &RigSession::message, q);
  }
  // GUI -> workers.
  connect(this, &RigSession::toChainThresholds, chain, &ChainWorker::setThresholds, q);
  connect(this, &RigSession::toChainClosedLoop, chain, &ChainWorker::setClosedLoop, q);
  connect(this, &RigSession::toCameraLux, camera, &CameraWorker::setLux, q);
  connect(this, &RigSession::toCameraSeed, camera, &CameraWorker::setSceneSeed, q);
  connect(this, &RigSession::toHeadTarget, pan_tilt, &PanTiltWorker::setTarget, q);
  connect(this, &RigSession::toHeadAutoSearch, pan_tilt, &PanTiltWorker::setAutoSearch, q);
  connect(this, &RigSession::toSurface, surface, &SurfaceWorker::compute, q);
  emit toChainClosedLoop(closed_loop_);
  if (!simulated()) emit toHeadAutoSearch(false);  // the head does not move a recording or this camera
}

RigSession::~RigSession() { shutdown(); }

void RigSession::start() {
  if (started_ || stopped_) return;
  started_ = true;
  // Which device the images come from, first in the log.
  if (o_.capture)
    emit message(o_.capture->right.empty()
                     ? tr("Live camera: %1 (both images side by side)").arg(QString::fromStdString(o_.capture->left))
                     : tr("Live camera: %1 and %2").arg(QString::fromStdString(o_.capture->left),
                                                        QString::fromStdString(o_.capture->right)));
  else if (!o_.replay_dir.empty())
    emit message(tr("Replaying the recorded pairs in %1").arg(QString::fromStdString(o_.replay_dir)));
  else
    emit message(tr("Simulated rig"));
  // The chain gets the higher priority: frames queue up behind it, not behind the camera.
  chain_thread_.start(QThread::HighPriority);
  surface_thread_.start(QThread::LowPriority);
  head_thread_.start();
  camera_thread_.start();
}

void RigSession::shutdown() {
  if (stopped_) return;
  stopped_ = true;
  // Producers first, so that nothing new is queued for the consumers being stopped.
  for (QThread* t : {&camera_thread_, &head_thread_, &chain_thread_, &surface_thread_}) {
    t->quit();
    t->wait();
  }
}

int RigSession::runningThreads() const {
  int n = 0;
  for (const QThread* t : {&camera_thread_, &head_thread_, &chain_thread_, &surface_thread_})
    n += t->isRunning() ? 1 : 0;
  return n;
}

void RigSession::onProcessed(const ProcessedFrame& frame) {
  if (stopped_) return;
  latest_ = frame;
  rate_.tick();
  if (frame.result) tracker_.update(frame.result->books);
  else tracker_.update({});
  if (frame.canny_high != canny_high_ || frame.hough != hough_) {
    canny_high_ = frame.canny_high;
    hough_ = frame.hough;
    emit thresholdsChanged(canny_high_, hough_);
  }
  emit frameProcessed(frame);
  emit booksUpdated(tracker_.books(), frame.frame.timestamp_s);
  maybeRequestSurface();
}

void RigSession::onLive() {
  std::optional<drivers::StereoFrame> f = live_box_->take();
  if (!f || stopped_) return;
  ++live_frames_;
  live_rate_.tick();
  emit liveFrame(*f);
}

void RigSession::maybeRequestSurface() {
  if (!surface_enabled_ || surface_busy_ || !latest_.result) return;
  if (since_surface_.isValid() && since_surface_.elapsed() < o_.surface_period_ms) return;
  SurfaceRequest r;
  r.image = latest_.frame.left;
  r.roi = latest_.result->left.roi;
  r.working_width_px = latest_.result->working_width_px;  // as the chain ran
  r.boundary = o_.chain.boundary;
  r.boundary.jpeg_chroma = false;  // the surface is the closed loop's, on the image as decoded
  r.grid = o_.surface_grid;
  r.sequence = ++surface_sequence_;
  surface_busy_ = true;
  since_surface_.start();
  emit toSurface(r);
}

void RigSession::onSurface(const SurfaceResult& result) {
  surface_busy_ = false;
  if (stopped_) return;
  if (!result.error.empty()) emit message(tr("Quality surface: %1").arg(QString::fromStdString(result.error)));
  else emit surfaceReady(result);
}

void RigSession::setThresholds(int canny_high, int hough) {
  canny_high_ = canny_high;
  hough_ = hough;
  emit toChainThresholds(canny_high, hough);
}

void RigSession::setClosedLoop(bool on) {
  closed_loop_ = on;
  emit toChainClosedLoop(on);
}

void RigSession::setLux(double lux) {
  lux_ = lux;
  emit toCameraLux(lux);
}

void RigSession::reseed() { setSceneSeed(seed_ + 1); }

void RigSession::setSceneSeed(quint64 seed) {
  seed_ = seed;
  tracker_.reset();
  emit toCameraSeed(seed);
  emit message(tr("New scene %1").arg(seed));
}

void RigSession::setHeadTarget(double pan_deg, double tilt_deg) { emit toHeadTarget(pan_deg, tilt_deg); }
void RigSession::setAutoSearch(bool on) { emit toHeadAutoSearch(on); }
void RigSession::setSurfaceEnabled(bool on) { surface_enabled_ = on; }

}  // namespace rovis::ui
