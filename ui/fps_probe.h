#pragma once
// Measures how often the live view updates: frames shown by the left image view per second,
// first in open loop, then in closed loop (each after a warm-up), printed to stdout.
#include <QObject>
#include <QElapsedTimer>

namespace rovis::ui {

class MainWindow;
class RigSession;

class FpsProbe : public QObject {
  Q_OBJECT
 public:
  FpsProbe(MainWindow* window, RigSession* session, double seconds, QObject* parent = nullptr);
  void start();
  double openLoopFps() const { return fps_[0]; }
  double closedLoopFps() const { return fps_[1]; }
  double openLoopResults() const { return results_[0]; }
  double closedLoopResults() const { return results_[1]; }

 signals:
  void finished(double open_loop_fps, double closed_loop_fps);

 private:
  void phase(int i);
  MainWindow* window_;
  RigSession* session_;
  double seconds_;
  double fps_[2] = {0, 0};
  double ms_[2] = {0, 0};
  double results_[2] = {0, 0};
};

}  // namespace rovis::ui
