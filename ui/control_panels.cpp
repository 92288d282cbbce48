#include "ui/control_panels.h"

#include <cmath>

#include <QCheckBox>
#include <QEvent>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QVBoxLayout>

namespace rovis::ui {
namespace {

QSlider* slider(int lo, int hi, QWidget* parent) {
  auto* s = new QSlider(Qt::Horizontal, parent);
  s->setRange(lo, hi);
  s->setMinimumHeight(36);  // a large target
  s->setPageStep(10);
  return s;
}

QPushButton* bigButton(QWidget* parent) {
  auto* b = new QPushButton(parent);
  b->setMinimumHeight(48);
  return b;
}

}  // namespace

ThresholdPanel::ThresholdPanel(QWidget* parent) : QWidget(parent) {
  auto* grid = new QGridLayout(this);
  th_label_ = new QLabel(this);
  thg_label_ = new QLabel(this);
  th_ = slider(0, 255, this);
  thg_ = slider(0, 100, this);
  th_spin_ = new QSpinBox(this);
  th_spin_->setRange(0, 255);
  thg_spin_ = new QSpinBox(this);
  thg_spin_->setRange(0, 100);
  closed_loop_ = new QCheckBox(this);
  closed_loop_->setMinimumHeight(36);
  readout_ = new QLabel(this);
  readout_->setWordWrap(true);
  readout_->setMinimumHeight(60);
  readout_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  grid->addWidget(th_label_, 0, 0);
  grid->addWidget(th_, 0, 1);
  grid->addWidget(th_spin_, 0, 2);
  grid->addWidget(thg_label_, 1, 0);
  grid->addWidget(thg_, 1, 1);
  grid->addWidget(thg_spin_, 1, 2);
  grid->addWidget(closed_loop_, 2, 0, 1, 3);
  grid->addWidget(readout_, 3, 0, 1, 3);
  grid->setRowStretch(4, 1);
  auto edited = [this] { emit thresholdsEdited(th_->value(), thg_->value()); };
  connect(th_, &QSlider::valueChanged, th_spin_, &QSpinBox::setValue);
  connect(thg_, &QSlider::valueChanged, thg_spin_, &QSpinBox::setValue);
  connect(th_spin_, &QSpinBox::valueChanged, th_, &QSlider::setValue);
  connect(thg_spin_, &QSpinBox::valueChanged, thg_, &QSlider::setValue);
  connect(th_, &QSlider::valueChanged, this, edited);
  connect(thg_, &QSlider::valueChanged, this, edited);
  connect(closed_loop_, &QCheckBox::toggled, this, &ThresholdPanel::closedLoopToggled);
  retranslate();
}

void ThresholdPanel::setThresholds(int canny_high, int hough) {
  const QSignalBlocker a(th_), b(thg_), c(th_spin_), d(thg_spin_);
  th_->setValue(canny_high);
  th_spin_->setValue(canny_high);
  thg_->setValue(hough);
  thg_spin_->setValue(hough);
}

void ThresholdPanel::setClosedLoop(bool on) {
  const QSignalBlocker b(closed_loop_);
  closed_loop_->setChecked(on);
}

bool ThresholdPanel::closedLoop() const { return closed_loop_->isChecked(); }
int ThresholdPanel::cannyHigh() const { return th_->value(); }
int ThresholdPanel::hough() const { return thg_->value(); }

void ThresholdPanel::showFrame(const ProcessedFrame& f) {
  last_ = f;
  setThresholds(f.canny_high, f.hough);
  QString text = tr("Thresholds T_H = %1 (T_L = %2), T_HG = %3")
                     .arg(f.canny_high)
                     .arg(0.4 * f.canny_high, 0, 'f', 1)
                     .arg(f.hough);
  if (f.controller.ran)
    text += "\n" + tr("Controller: y = %1, %2 evaluations, %3")
                       .arg(f.controller.y, 0, 'f', 4)
                       .arg(f.controller.evaluations)
                       .arg(f.controller.converged ? tr("converged") : tr("stopped at the limit"));
  else
    text += "\n" + tr("Open loop (manual thresholds)");
  text += "\n" + tr("Processing: %1 ms per stereo pair").arg(f.process_ms, 0, 'f', 0);
  readout_->setText(text);
}

void ThresholdPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

void ThresholdPanel::retranslate() {
  th_label_->setText(tr("Canny T_H"));
  thg_label_->setText(tr("Hough T_HG"));
  th_->setAccessibleName(tr("Canny threshold T_H"));
  thg_->setAccessibleName(tr("Hough threshold T_HG"));
  closed_loop_->setText(tr("Closed loop (the controller chooses the thresholds)"));
  if (last_.processed_frames) showFrame(last_);
  else readout_->setText(tr("Waiting for the first stereo pair..."));
}

RigPanel::RigPanel(QWidget* parent) : QWidget(parent) {
  auto* grid = new QGridLayout(this);
  lux_label_ = new QLabel(this);
  pan_label_ = new QLabel(this);
  tilt_label_ = new QLabel(this);
  lux_ = slider(15, 1200, this);
  lux_->setPageStep(50);
  pan_ = slider(-120, 120, this);
  tilt_ = slider(-85, 10, this);
  pan_->setValue(0);
  tilt_->setValue(-50);
  reseed_ = bigButton(this);
  home_ = bigButton(this);
  search_ = new QCheckBox(this);
  search_->setChecked(true);
  search_->setMinimumHeight(36);
  head_ = new QLabel(this);
  scene_ = new QLabel(this);
  grid->addWidget(lux_label_, 0, 0);
  grid->addWidget(lux_, 0, 1);
  grid->addWidget(scene_, 1, 0);
  grid->addWidget(reseed_, 1, 1);
  grid->addWidget(pan_label_, 2, 0);
  grid->addWidget(pan_, 2, 1);
  grid->addWidget(tilt_label_, 3, 0);
  grid->addWidget(tilt_, 3, 1);
  grid->addWidget(home_, 4, 0);
  grid->addWidget(search_, 4, 1);
  grid->addWidget(head_, 5, 0, 1, 2);
  grid->setRowStretch(6, 1);
  connect(lux_, &QSlider::valueChanged, this, [this](int v) {
    lux_label_->setText(tr("Light: %1 lx").arg(v));
    emit luxChanged(v);
  });
  connect(reseed_, &QPushButton::clicked, this, &RigPanel::reseedClicked);
  auto target = [this] { emit headTargetRequested(pan_->value(), tilt_->value()); };
  connect(pan_, &QSlider::sliderReleased, this, target);
  connect(tilt_, &QSlider::sliderReleased, this, target);
  connect(pan_, &QSlider::actionTriggered, this, [this, target](int action) {
    if (action != QAbstractSlider::SliderMove) QMetaObject::invokeMethod(this, target, Qt::QueuedConnection);
  });
  connect(tilt_, &QSlider::actionTriggered, this, [this, target](int action) {
    if (action != QAbstractSlider::SliderMove) QMetaObject::invokeMethod(this, target, Qt::QueuedConnection);
  });
  connect(home_, &QPushButton::clicked, this, [this] {
    pan_->setValue(0);
    tilt_->setValue(-50);
    emit headTargetRequested(0, -50);
  });
  connect(search_, &QCheckBox::toggled, this, &RigPanel::autoSearchToggled);
  retranslate();
}

void RigPanel::setLux(double lux) {
  const QSignalBlocker b(lux_);
  lux_->setValue(static_cast<int>(std::lround(lux)));
  lux_label_->setText(tr("Light: %1 lx").arg(lux_->value()));
}

void RigPanel::showHead(const drivers::PanTiltState& s, bool searching) {
  head_state_ = s;
  searching_ = searching;
  head_->setText(tr("Head: pan %1 deg, tilt %2 deg%3")
                     .arg(s.pan_deg, 0, 'f', 1)
                     .arg(s.tilt_deg, 0, 'f', 1)
                     .arg(searching ? tr(", searching for the marker")
                                    : (s.moving ? tr(", moving") : QString())));
}

void RigPanel::showScene(quint64 seed) {
  seed_ = seed;
  scene_->setText(tr("Scene %1").arg(seed));
}

void RigPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

void RigPanel::retranslate() {
  lux_label_->setText(tr("Light: %1 lx").arg(lux_->value()));
  lux_->setAccessibleName(tr("Illuminance of the simulated desk"));
  pan_label_->setText(tr("Pan"));
  tilt_label_->setText(tr("Tilt"));
  reseed_->setText(tr("New scene"));
  home_->setText(tr("Head home"));
  search_->setText(tr("Search for the marker when it is lost"));
  showHead(head_state_, searching_);
  showScene(seed_);
}

FetchPanel::FetchPanel(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  summary_ = new QLabel(this);
  summary_->setWordWrap(true);
  summary_->setMinimumHeight(70);
  QFont f = summary_->font();
  f.setPointSizeF(f.pointSizeF() * 1.3);
  summary_->setFont(f);
  fetch_ = bigButton(this);
  fetch_->setObjectName("fetchButton");
  fetch_->setMinimumHeight(64);
  QFont bf = fetch_->font();
  bf.setPointSizeF(bf.pointSizeF() * 1.5);
  bf.setBold(true);
  fetch_->setFont(bf);
  previous_ = bigButton(this);
  next_ = bigButton(this);
  cancel_ = bigButton(this);
  scan_ = bigButton(this);
  scan_->setCheckable(true);
  auto* row = new QHBoxLayout;
  row->addWidget(previous_);
  row->addWidget(next_);
  auto* row2 = new QHBoxLayout;
  row2->addWidget(scan_);
  row2->addWidget(cancel_);
  v->addWidget(summary_);
  v->addWidget(fetch_);
  v->addLayout(row);
  v->addLayout(row2);
  v->addStretch(1);
  for (QPushButton* b : {fetch_, previous_, next_, cancel_, scan_}) b->setFocusPolicy(Qt::NoFocus);
  connect(fetch_, &QPushButton::clicked, this, &FetchPanel::fetchClicked);
  connect(next_, &QPushButton::clicked, this, &FetchPanel::nextClicked);
  connect(previous_, &QPushButton::clicked, this, &FetchPanel::previousClicked);
  connect(cancel_, &QPushButton::clicked, this, &FetchPanel::cancelClicked);
  connect(scan_, &QPushButton::toggled, this, &FetchPanel::scanningToggled);
  retranslate();
}

void FetchPanel::showSelection(const TrackedBook* book) {
  if (book) book_ = *book;
  else book_.reset();
  fetch_->setEnabled(book != nullptr);
  if (!book) {
    summary_->setText(tr("No book selected. N: next book, P: previous book, "
                         "Space: scanning mode."));
    return;
  }
  const auto& o = book->book.frame.origin;
  // A book under another one: the arm has to move that one first, which the operator must know
  // before confirming.
  const QString text =
      book->book.under_another
          ? tr("Book %1 at (%2, %3, %4) mm, Psi %5 deg, lies under another book, which the arm "
               "must move first. Enter: fetch it, Esc: cancel.")
          : tr("Book %1 at (%2, %3, %4) mm, Psi %5 deg. Enter: fetch it, Esc: cancel.");
  summary_->setText(text.arg(book->id)
                        .arg(o[0] * 1000, 0, 'f', 0)
                        .arg(o[1] * 1000, 0, 'f', 0)
                        .arg(o[2] * 1000, 0, 'f', 0)
                        .arg(book->book.frame.psi_deg, 0, 'f', 1));
}

void FetchPanel::setScanning(bool on) {
  const QSignalBlocker b(scan_);
  scan_->setChecked(on);
}

void FetchPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

void FetchPanel::retranslate() {
  fetch_->setText(tr("Fetch this book"));
  previous_->setText(tr("Previous book"));
  next_->setText(tr("Next book"));
  cancel_->setText(tr("Cancel"));
  scan_->setText(tr("Scanning mode"));
  showSelection(book_ ? &*book_ : nullptr);
}

}  // namespace rovis::ui
