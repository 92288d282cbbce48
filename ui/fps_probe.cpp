#include "ui/fps_probe.h"

#include <cstdio>
#include <memory>

#include <QTimer>

#include "ui/main_window.h"
#include "ui/rig_session.h"

namespace rovis::ui {

FpsProbe::FpsProbe(MainWindow* window, RigSession* session, double seconds, QObject* parent)
    : QObject(parent), window_(window), session_(session), seconds_(seconds) {}

void FpsProbe::start() { phase(0); }

void FpsProbe::phase(int i) {
  if (i == 2) {
    std::printf("live view: open loop %.1f fps (results %.1f/s), closed loop %.1f fps (results %.1f/s)\n",
                fps_[0], results_[0], fps_[1], results_[1]);
    std::fflush(stdout);
    emit finished(fps_[0], fps_[1]);
    return;
  }
  session_->setClosedLoop(i == 1);
  const int warmup_ms = 3000;
  QTimer::singleShot(warmup_ms, this, [this, i] {
    auto frames0 = std::make_shared<unsigned long long>(window_->leftView()->framesShown());
    auto pairs0 = std::make_shared<unsigned long long>(window_->leftView()->resultsShown());
    auto t = std::make_shared<QElapsedTimer>();
    t->start();
    auto sum_ms = std::make_shared<double>(0);
    auto n = std::make_shared<int>(0);
    auto c = connect(session_, &RigSession::frameProcessed, this, [sum_ms, n](const ProcessedFrame& f) {
      *sum_ms += f.process_ms;
      ++*n;
    });
    QTimer::singleShot(static_cast<int>(seconds_ * 1000), this, [=] {
      disconnect(c);
      const double s = t->nsecsElapsed() * 1e-9;
      fps_[i] = (window_->leftView()->framesShown() - *frames0) / s;
      results_[i] = (window_->leftView()->resultsShown() - *pairs0) / s;
      ms_[i] = *n ? *sum_ms / *n : 0;
      std::printf("%s: %llu images shown in %.1f s = %.1f fps; %llu results (overlays) = %.1f per s, "
                  "%.0f ms per pair in the chain\n",
                  i == 0 ? "open loop" : "closed loop", window_->leftView()->framesShown() - *frames0, s,
                  fps_[i], window_->leftView()->resultsShown() - *pairs0, results_[i], ms_[i]);
      std::fflush(stdout);
      phase(i + 1);
    });
  });
}

}  // namespace rovis::ui
