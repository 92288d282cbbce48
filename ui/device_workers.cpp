#include "ui/device_workers.h"

#include <chrono>

#include "common/error.h"
#include "drivers/sim_stereo_camera.h"

namespace rovis::ui {

CameraWorker::CameraWorker(std::unique_ptr<drivers::StereoCamera> camera,
                           std::shared_ptr<FrameMailbox> box, std::shared_ptr<FrameMailbox> live,
                           int interval_ms)
    : camera_(std::move(camera)), box_(std::move(box)), live_(std::move(live)), timer_(new QTimer(this)) {
  timer_->setInterval(interval_ms);
  timer_->setTimerType(Qt::PreciseTimer);
  connect(timer_, &QTimer::timeout, this, &CameraWorker::grabOne);
}

CameraWorker::~CameraWorker() = default;

void CameraWorker::start() {
  timer_->start();
  grabOne();
}

void CameraWorker::stop() { timer_->stop(); }

void CameraWorker::grabOne() {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    drivers::StereoFrame f = camera_->grab();
    faulty_ = false;
    if (live_ && live_->put(f)) emit liveAvailable();  // shares the pixels
    if (box_->put(std::move(f))) emit frameAvailable();
  } catch (const Error& e) {
    if (!faulty_) emit deviceError(QString::fromStdString(e.what()));  // once per fault
    faulty_ = true;
  }
  emit grabbed(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                   .count());
}

void CameraWorker::setLux(double lux) {
  if (auto* sim = dynamic_cast<drivers::SimStereoCamera*>(camera_.get())) {
    try {
      sim->setLux(lux);
    } catch (const Error& e) {
      emit deviceError(QString::fromStdString(e.what()));
    }
  }
}

void CameraWorker::setSceneSeed(quint64 seed) {
  if (auto* sim = dynamic_cast<drivers::SimStereoCamera*>(camera_.get())) {
    sim->setSceneSeed(seed);
    emit sceneChanged(seed);
  }
}

PanTiltWorker::PanTiltWorker(std::shared_ptr<drivers::PanTilt> head,
                             const drivers::MarkerSearchOptions& search)
    : head_(std::move(head)), search_(search), timer_(new QTimer(this)) {
  timer_->setInterval(50);
  connect(timer_, &QTimer::timeout, this, &PanTiltWorker::poll);
}

PanTiltWorker::~PanTiltWorker() = default;

void PanTiltWorker::start() {
  timer_->start();
  poll();
}

void PanTiltWorker::stop() { timer_->stop(); }

void PanTiltWorker::command(const std::optional<cv::Point2d>& target) {
  if (target) {
    try {
      head_->setTarget(target->x, target->y);
    } catch (const Error& e) {
      emit deviceError(QString::fromStdString(e.what()));
    }
  }
  if (search_.searching() != was_searching_ || target) {
    was_searching_ = search_.searching();
    emit searchChanged(search_.searching(), search_.waypoint());
  }
}

void PanTiltWorker::poll() {
  try {
    last_ = head_->state();
  } catch (const Error& e) {
    emit deviceError(QString::fromStdString(e.what()));
    return;
  }
  emit stateChanged(last_);
  if (auto_search_) command(search_.tick(last_, clock_()));
}

void PanTiltWorker::setTarget(double pan_deg, double tilt_deg) {
  search_.reset();
  command(std::nullopt);
  try {
    head_->setTarget(pan_deg, tilt_deg);
  } catch (const Error& e) {
    emit deviceError(QString::fromStdString(e.what()));
  }
}

void PanTiltWorker::setAutoSearch(bool on) {
  auto_search_ = on;
  if (!on) {
    search_.reset();
    command(std::nullopt);
  }
}

void PanTiltWorker::markerObservation(bool seen) {
  if (!auto_search_) return;
  try {
    last_ = head_->state();
  } catch (const Error&) {
    return;  // reported by poll()
  }
  command(search_.update(seen, last_, clock_()));
}

}  // namespace rovis::ui
