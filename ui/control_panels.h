#pragma once
// Docked panels: thresholds (manual sliders, closed loop, the controller's readout), the
// simulated rig (light, scene, head), and the fetch panel (selection and confirmation, with
// large targets). They show values and emit what the operator asks for; they compute nothing.
#include <QWidget>

#include "drivers/pan_tilt.h"
#include "ui/book_tracker.h"
#include "ui/frame_types.h"

class QCheckBox;
class QLabel;
class QPushButton;
class QSlider;
class QSpinBox;

namespace rovis::ui {

class ThresholdPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ThresholdPanel(QWidget* parent = nullptr);
  void setThresholds(int canny_high, int hough);  // does not emit
  void setClosedLoop(bool on);                    // does not emit
  bool closedLoop() const;
  int cannyHigh() const;
  int hough() const;
  void showFrame(const ProcessedFrame& f);

 signals:
  void thresholdsEdited(int canny_high, int hough);
  void closedLoopToggled(bool on);

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  QLabel *th_label_, *thg_label_, *readout_;
  QSlider *th_, *thg_;
  QSpinBox *th_spin_, *thg_spin_;
  QCheckBox* closed_loop_;
  ProcessedFrame last_;
};

class RigPanel : public QWidget {
  Q_OBJECT
 public:
  explicit RigPanel(QWidget* parent = nullptr);
  void setLux(double lux);  // does not emit
  void showHead(const drivers::PanTiltState& s, bool searching);
  void showScene(quint64 seed);

 signals:
  void luxChanged(double lux);
  void reseedClicked();
  void headTargetRequested(double pan_deg, double tilt_deg);
  void autoSearchToggled(bool on);

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  QLabel *lux_label_, *pan_label_, *tilt_label_, *head_, *scene_;
  QSlider *lux_, *pan_, *tilt_;
  QPushButton *reseed_, *home_;
  QCheckBox* search_;
  drivers::PanTiltState head_state_;
  bool searching_ = false;
  quint64 seed_ = 0;
};

class FetchPanel : public QWidget {
  Q_OBJECT
 public:
  explicit FetchPanel(QWidget* parent = nullptr);
  void showSelection(const TrackedBook* book);
  void setScanning(bool on);

 signals:
  void fetchClicked();
  void nextClicked();
  void previousClicked();
  void cancelClicked();
  void scanningToggled(bool on);

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  QLabel* summary_;
  QPushButton *fetch_, *next_, *previous_, *cancel_, *scan_;
  std::optional<TrackedBook> book_;
};

}  // namespace rovis::ui
