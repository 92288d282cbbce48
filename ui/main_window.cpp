#include "ui/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QLabel>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QToolBar>
#include <QVBoxLayout>

#include "ui/book_list.h"
#include "ui/book_selection.h"
#include "ui/control_panels.h"
#include "ui/desk_view_3d.h"
#include "ui/rig_session.h"
#include "ui/surface_view.h"
#include "ui/theme.h"

namespace rovis::ui {
namespace {

QDockWidget* dock(const QString& object_name, QWidget* content, QMainWindow* w,
                  Qt::DockWidgetArea area) {
  auto* d = new QDockWidget(w);
  d->setObjectName(object_name);
  d->setWidget(content);
  d->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  w->addDockWidget(area, d);
  return d;
}

QWidget* captioned(QLabel* caption, QWidget* view, QWidget* parent) {
  auto* w = new QWidget(parent);
  auto* v = new QVBoxLayout(w);
  v->setContentsMargins(2, 2, 2, 2);
  v->addWidget(caption);
  v->addWidget(view, 1);
  return w;
}

}  // namespace

MainWindow::MainWindow(RigSession* session, QWidget* parent)
    : QMainWindow(parent), session_(session), selection_(new BookSelection(this)) {
  setObjectName("rovisMainWindow");
  createViews();
  createActions();
  connectAll();
  retranslate();
  updateLayers();
  restoreSettings();
  if (!session_->simulated()) {  // no simulated rig to drive
    dock_rig_->hide();
    reseed_->setEnabled(false);
    desk3d_->useMeasuredDesk(true);  // nor its desk layout: the desk the chain measures
  }
}

MainWindow::~MainWindow() = default;

void MainWindow::createViews() {
  left_ = new ImageView(ImageView::Side::kLeft, this);
  right_ = new ImageView(ImageView::Side::kRight, this);
  left_->setDeskGeometry(session_->options().chain.desk);
  right_->setDeskGeometry(session_->options().chain.desk);
  left_caption_ = new QLabel(this);
  right_caption_ = new QLabel(this);
  auto* split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(captioned(left_caption_, left_, split));
  split->addWidget(captioned(right_caption_, right_, split));
  setCentralWidget(split);

  thresholds_ = new ThresholdPanel(this);
  rig_ = new RigPanel(this);
  surface_ = new SurfaceView(this);
  desk3d_ = new DeskView3D(this);
  desk3d_->setDesk(session_->options().camera.scene.desk);
  reset_view_ = new QPushButton(this);
  reset_view_->setFocusPolicy(Qt::NoFocus);
  auto* view3d = new QWidget(this);
  auto* v3 = new QVBoxLayout(view3d);
  v3->setContentsMargins(0, 0, 0, 0);
  v3->addWidget(desk3d_, 1);
  v3->addWidget(reset_view_);
  list_ = new BookList(this);
  fetch_ = new FetchPanel(this);
  auto* books = new QWidget(this);
  auto* vb = new QVBoxLayout(books);
  vb->setContentsMargins(0, 0, 0, 0);
  vb->addWidget(list_, 1);
  vb->addWidget(fetch_);
  log_ = new QPlainTextEdit(this);
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(500);
  log_->setFocusPolicy(Qt::NoFocus);

  // Left and right columns run the full height; the 3D view and the log sit under the images.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
  dock_books_ = dock("dockBooks", books, this, Qt::LeftDockWidgetArea);
  dock_rig_ = dock("dockRig", rig_, this, Qt::LeftDockWidgetArea);
  dock_thresholds_ = dock("dockThresholds", thresholds_, this, Qt::RightDockWidgetArea);
  dock_surface_ = dock("dockSurface", surface_, this, Qt::RightDockWidgetArea);
  dock_3d_ = dock("dock3d", view3d, this, Qt::BottomDockWidgetArea);
  dock_log_ = dock("dockLog", log_, this, Qt::BottomDockWidgetArea);
  splitDockWidget(dock_3d_, dock_log_, Qt::Horizontal);
  resizeDocks({dock_3d_, dock_log_}, {560, 260}, Qt::Horizontal);
  resizeDocks({dock_3d_}, {380}, Qt::Vertical);
  resizeDocks({dock_books_, dock_thresholds_}, {400, 420}, Qt::Horizontal);

  status_rate_ = new QLabel(this);
  status_chain_ = new QLabel(this);
  status_dropped_ = new QLabel(this);
  status_marker_ = new QLabel(this);
  status_marker_->setObjectName("statusMarker");
  for (QLabel* l : {status_rate_, status_chain_, status_dropped_, status_marker_})
    statusBar()->addPermanentWidget(l);
  rig_->setLux(session_->lux());
  rig_->showScene(session_->sceneSeed());
  thresholds_->setThresholds(session_->thresholdsCannyHigh(), session_->thresholdsHough());
  thresholds_->setClosedLoop(session_->closedLoop());
}

void MainWindow::createActions() {
  auto make = [this](QKeySequence key, bool checkable = false) {
    auto* a = new QAction(this);
    if (!key.isEmpty()) a->setShortcut(key);
    // Also when a floating dock has the focus: the operator has one window.
    a->setShortcutContext(Qt::ApplicationShortcut);
    a->setCheckable(checkable);
    addAction(a);  // active whenever the window is, menus or not
    return a;
  };
  const Layer layers[] = {Layer::kRoi, Layer::kEdges, Layer::kLines, Layer::kCandidates,
                          Layer::kBooks};
  const char* keys[] = {"1", "2", "3", "4", "5"};
  const bool on[] = {true, false, true, false, true};
  for (int i = 0; i < 5; ++i) {
    layer_actions_[layers[i]] = make(QKeySequence(keys[i]), true);
    layer_actions_[layers[i]]->setChecked(on[i]);
  }
  next_ = make(QKeySequence(Qt::Key_N));
  previous_ = make(QKeySequence(Qt::Key_P));
  confirm_ = make(QKeySequence(Qt::Key_Return));
  confirm_->setShortcuts({QKeySequence(Qt::Key_Return), QKeySequence(Qt::Key_Enter),
                          QKeySequence(Qt::Key_F)});
  cancel_ = make(QKeySequence(Qt::Key_Escape));
  scanning_ = make(QKeySequence(Qt::Key_S), true);
  switch_ = make(QKeySequence(Qt::Key_Space));
  high_contrast_ = make(QKeySequence(Qt::Key_H), true);
  reset_3d_ = make(QKeySequence(Qt::Key_R));
  reseed_ = make(QKeySequence(Qt::CTRL | Qt::Key_N));
  closed_loop_ = make(QKeySequence(Qt::Key_C), true);
  closed_loop_->setChecked(session_->closedLoop());
  quit_ = make(QKeySequence(Qt::CTRL | Qt::Key_Q));
  lang_group_ = new QActionGroup(this);
  lang_en_ = make(QKeySequence(), true);
  lang_de_ = make(QKeySequence(), true);
  lang_group_->addAction(lang_en_);
  lang_group_->addAction(lang_de_);
  lang_en_->setChecked(true);

  menu_select_ = menuBar()->addMenu(QString());
  for (QAction* a : {next_, previous_, confirm_, cancel_, scanning_, switch_}) menu_select_->addAction(a);
  menu_view_ = menuBar()->addMenu(QString());
  for (auto& [l, a] : layer_actions_) menu_view_->addAction(a);
  menu_view_->addSeparator();
  menu_view_->addAction(high_contrast_);
  menu_view_->addAction(reset_3d_);
  menu_rig_ = menuBar()->addMenu(QString());
  menu_rig_->addAction(closed_loop_);
  menu_rig_->addAction(reseed_);
  menu_rig_->addSeparator();
  menu_rig_->addAction(quit_);
  menu_language_ = menuBar()->addMenu(QString());
  menu_language_->addAction(lang_en_);
  menu_language_->addAction(lang_de_);
  auto* bar = addToolBar(QString("layers"));
  bar->setObjectName("toolbarLayers");
  bar->setIconSize(QSize(32, 32));
  for (auto& [l, a] : layer_actions_) bar->addAction(a);
}

void MainWindow::connectAll() {
  // Rig session -> views.
  connect(session_, &RigSession::frameProcessed, this, &MainWindow::showFrame);
  connect(session_, &RigSession::liveFrame, this, [this](const drivers::StereoFrame& f) {
    left_->setImage(f);
    right_->setImage(f);
  });
  connect(session_, &RigSession::booksUpdated, selection_, &BookSelection::setBooks);
  connect(session_, &RigSession::surfaceReady, this, [this](const SurfaceResult& r) {
    surface_->setSurface(r.surface, r.compute_ms);
  });
  connect(session_, &RigSession::headStateChanged, this, [this](const drivers::PanTiltState& s) {
    rig_->showHead(s, session_->searching());
  });
  connect(session_, &RigSession::message, this, &MainWindow::log);
  // Operator -> rig session.
  connect(thresholds_, &ThresholdPanel::thresholdsEdited, session_, &RigSession::setThresholds);
  connect(thresholds_, &ThresholdPanel::closedLoopToggled, session_, &RigSession::setClosedLoop);
  connect(thresholds_, &ThresholdPanel::closedLoopToggled, closed_loop_, &QAction::setChecked);
  connect(closed_loop_, &QAction::toggled, this, [this](bool on) {
    thresholds_->setClosedLoop(on);
    session_->setClosedLoop(on);
  });
  connect(surface_, &SurfaceView::thresholdsPicked, this, [this](int th, int thg) {
    thresholds_->setThresholds(th, thg);
    surface_->setOperatingPoint(th, thg);
    session_->setThresholds(th, thg);
    log(tr("Thresholds set on the surface: T_H = %1, T_HG = %2").arg(th).arg(thg));
  });
  connect(rig_, &RigPanel::luxChanged, session_, &RigSession::setLux);
  connect(rig_, &RigPanel::reseedClicked, reseed_, &QAction::trigger);
  connect(reseed_, &QAction::triggered, this, [this] {
    session_->reseed();
    rig_->showScene(session_->sceneSeed());
  });
  connect(rig_, &RigPanel::headTargetRequested, session_, &RigSession::setHeadTarget);
  connect(rig_, &RigPanel::autoSearchToggled, session_, &RigSession::setAutoSearch);
  // Selection, in step everywhere.
  connect(selection_, &BookSelection::booksChanged, this, [this] {
    const auto& b = selection_->books();
    list_->setBooks(b);
    left_->setBooks(b);
    right_->setBooks(b);
    desk3d_->setBooks(b);
    fetch_->showSelection(selection_->currentBook());
  });
  connect(selection_, &BookSelection::currentChanged, this, &MainWindow::showSelection);
  connect(list_, &BookList::bookSelected, selection_, &BookSelection::select);
  connect(left_, &ImageView::bookClicked, selection_, &BookSelection::select);
  connect(right_, &ImageView::bookClicked, selection_, &BookSelection::select);
  connect(desk3d_, &DeskView3D::bookClicked, selection_, &BookSelection::select);
  connect(next_, &QAction::triggered, selection_, &BookSelection::next);
  connect(previous_, &QAction::triggered, selection_, &BookSelection::previous);
  connect(confirm_, &QAction::triggered, selection_, &BookSelection::confirm);
  connect(cancel_, &QAction::triggered, selection_, &BookSelection::cancel);
  connect(scanning_, &QAction::toggled, selection_, &BookSelection::setScanning);
  connect(switch_, &QAction::triggered, this, &MainWindow::switchPressed);
  connect(fetch_, &FetchPanel::fetchClicked, selection_, &BookSelection::confirm);
  connect(fetch_, &FetchPanel::nextClicked, selection_, &BookSelection::next);
  connect(fetch_, &FetchPanel::previousClicked, selection_, &BookSelection::previous);
  connect(fetch_, &FetchPanel::cancelClicked, selection_, &BookSelection::cancel);
  connect(fetch_, &FetchPanel::scanningToggled, selection_, &BookSelection::setScanning);
  connect(selection_, &BookSelection::scanningChanged, this, [this](bool on) {
    scanning_->setChecked(on);
    fetch_->setScanning(on);
    log(on ? tr("Scanning mode on: press Space to fetch the highlighted book")
           : tr("Scanning mode off"));
  });
  connect(selection_, &BookSelection::fetchRequested, this, [this](const FetchRequest& r) {
    log(tr("Fetch request sent to the arm: book %1 at (%2, %3, %4) mm, Psi %5 deg")
            .arg(r.id)
            .arg(r.position_m[0] * 1000, 0, 'f', 1)
            .arg(r.position_m[1] * 1000, 0, 'f', 1)
            .arg(r.position_m[2] * 1000, 0, 'f', 1)
            .arg(r.psi_deg, 0, 'f', 1));
    emit fetchRequested(r);
  });
  connect(selection_, &BookSelection::cancelled, this, [this] { log(tr("Selection cancelled")); });
  connect(selection_, &BookSelection::nothingToConfirm, this,
          [this] { log(tr("No book selected: press N for the next book")); });
  // View options.
  for (auto& [l, a] : layer_actions_) connect(a, &QAction::toggled, this, &MainWindow::updateLayers);
  connect(high_contrast_, &QAction::toggled, this, &MainWindow::setHighContrast);
  connect(reset_3d_, &QAction::triggered, desk3d_, &DeskView3D::resetView);
  connect(reset_view_, &QPushButton::clicked, desk3d_, &DeskView3D::resetView);
  connect(quit_, &QAction::triggered, this, &QWidget::close);
  connect(lang_en_, &QAction::triggered, this, [this] { setLanguage("en"); });
  connect(lang_de_, &QAction::triggered, this, [this] { setLanguage("de"); });
}

void MainWindow::showFrame(const ProcessedFrame& f) {
  left_->setFrame(f);
  right_->setFrame(f);
  thresholds_->showFrame(f);
  surface_->setOperatingPoint(f.canny_high, f.hough);
  surface_->setPath(f.controller.ran ? f.controller.path : std::vector<cv::Point>{});
  desk3d_->setRig(f.frame.calibration);
  if (f.result) desk3d_->setMeasuredDesk(*f.result);
  if (f.error != last_error_) {
    if (!f.error.empty()) log(QString::fromStdString(f.error));
    last_error_ = f.error;
  }
  updateStatus();
}

void MainWindow::showSelection(int id) {
  list_->setSelected(id);
  left_->setSelected(id);
  right_->setSelected(id);
  desk3d_->setSelected(id);
  fetch_->showSelection(selection_->currentBook());
}

void MainWindow::switchPressed() {
  if (selection_->scanning()) selection_->confirm();
  else selection_->setScanning(true);
}

void MainWindow::updateLayers() {
  OverlayToggles t;
  t.roi = layer_actions_[Layer::kRoi]->isChecked();
  t.edges = layer_actions_[Layer::kEdges]->isChecked();
  t.lines = layer_actions_[Layer::kLines]->isChecked();
  t.candidates = layer_actions_[Layer::kCandidates]->isChecked();
  t.books = layer_actions_[Layer::kBooks]->isChecked();
  left_->setLayers(t);
  right_->setLayers(t);
}

void MainWindow::updateStatus() {
  const ProcessedFrame& f = session_->latest();
  status_rate_->setText(tr("Live view: %1 fps, results: %2 fps")
                            .arg(session_->viewFps(), 0, 'f', 1)
                            .arg(session_->chainFps(), 0, 'f', 1));
  status_chain_->setText(tr("Processing: %1 ms").arg(f.process_ms, 0, 'f', 0));
  status_dropped_->setText(tr("Dropped frames: %1").arg(f.dropped_frames));
  status_marker_->setText(f.marker_seen        ? tr("Marker: in view")
                          : f.desk_from_stereo ? tr("Marker: not in view, desk measured in stereo")
                          : session_->searching() ? tr("Marker: searching")
                                                  : tr("Marker: not in view"));
}

void MainWindow::log(const QString& line) {
  log_->appendPlainText(QTime::currentTime().toString("HH:mm:ss ") + line);
}

bool MainWindow::setLanguage(const QString& code) {
  if (!language_.set(code)) {
    log(tr("No translation for language \"%1\"").arg(code));
    return false;
  }
  (code == "de" ? lang_de_ : lang_en_)->setChecked(true);
  return true;
}

void MainWindow::setHighContrast(bool on) {
  if (high_contrast_->isChecked() != on) high_contrast_->setChecked(on);  // comes back here
  applyTheme(*qApp, on);
  left_->setHighContrast(on);
  right_->setHighContrast(on);
  desk3d_->setHighContrast(on);
}

void MainWindow::setClosedLoop(bool on) { closed_loop_->setChecked(on); }

bool MainWindow::highContrast() const { return high_contrast_->isChecked(); }

void MainWindow::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QMainWindow::changeEvent(e);
}

void MainWindow::retranslate() {
  setWindowTitle(tr("ROVIS desk: book recognition for the robot arm"));
  left_caption_->setText(tr("Left camera"));
  right_caption_->setText(tr("Right camera"));
  dock_books_->setWindowTitle(tr("Books"));
  dock_rig_->setWindowTitle(tr("Simulated rig"));
  dock_thresholds_->setWindowTitle(tr("Thresholds"));
  dock_surface_->setWindowTitle(tr("Quality surface"));
  dock_3d_->setWindowTitle(tr("Desk in 3D"));
  dock_log_->setWindowTitle(tr("Log"));
  reset_view_->setText(tr("Reset 3D view (R)"));
  layer_actions_[Layer::kRoi]->setText(tr("ROI and marker"));
  layer_actions_[Layer::kEdges]->setText(tr("Canny edges"));
  layer_actions_[Layer::kLines]->setText(tr("Hough lines"));
  layer_actions_[Layer::kCandidates]->setText(tr("Book candidates"));
  layer_actions_[Layer::kBooks]->setText(tr("Books"));
  next_->setText(tr("Next book"));
  previous_->setText(tr("Previous book"));
  confirm_->setText(tr("Fetch this book"));
  cancel_->setText(tr("Cancel"));
  scanning_->setText(tr("Scanning mode"));
  switch_->setText(tr("Single switch (start scanning / fetch)"));
  high_contrast_->setText(tr("High contrast"));
  reset_3d_->setText(tr("Reset 3D view"));
  reseed_->setText(tr("New scene"));
  closed_loop_->setText(tr("Closed loop"));
  quit_->setText(tr("Quit"));
  lang_en_->setText("English");
  lang_de_->setText("Deutsch");
  menu_select_->setTitle(tr("&Selection"));
  menu_view_->setTitle(tr("&View"));
  menu_rig_->setTitle(tr("&Rig"));
  menu_language_->setTitle(tr("&Language"));
  updateStatus();
}

void MainWindow::saveSettings() const {
  QSettings s;
  s.setValue("window/geometry", saveGeometry());
  if (session_->simulated()) s.setValue("window/state", saveState());  // keeps the rig's dock
  s.setValue("thresholds/canny_high", thresholds_->cannyHigh());
  s.setValue("thresholds/hough", thresholds_->hough());
  s.setValue("thresholds/closed_loop", thresholds_->closedLoop());
  const char* names[] = {"roi", "edges", "lines", "candidates", "books"};
  int i = 0;
  for (auto& [l, a] : layer_actions_) s.setValue(QString("overlay/") + names[i++], a->isChecked());
  s.setValue("ui/language", language_.current());
  s.setValue("ui/high_contrast", high_contrast_->isChecked());
  s.setValue("selection/scan_interval_ms", selection_->scanIntervalMs());
}

void MainWindow::restoreSettings() {
  QSettings s;
  if (s.contains("window/geometry")) restoreGeometry(s.value("window/geometry").toByteArray());
  if (s.contains("window/state")) restoreState(s.value("window/state").toByteArray());
  if (s.contains("thresholds/canny_high")) {
    const int th = s.value("thresholds/canny_high").toInt(), thg = s.value("thresholds/hough").toInt();
    thresholds_->setThresholds(th, thg);
    session_->setThresholds(th, thg);
  }
  if (s.contains("thresholds/closed_loop")) closed_loop_->setChecked(s.value("thresholds/closed_loop").toBool());
  const char* names[] = {"roi", "edges", "lines", "candidates", "books"};
  int i = 0;
  for (auto& [l, a] : layer_actions_) {
    const QString key = QString("overlay/") + names[i++];
    if (s.contains(key)) a->setChecked(s.value(key).toBool());
  }
  if (s.contains("ui/language")) setLanguage(s.value("ui/language").toString());
  if (s.value("ui/high_contrast", false).toBool()) setHighContrast(true);
  selection_->setScanInterval(s.value("selection/scan_interval_ms", 1500).toInt());
}

void MainWindow::closeEvent(QCloseEvent* e) {
  saveSettings();
  session_->shutdown();  // every worker thread: quit(); wait()
  QMainWindow::closeEvent(e);
}

}  // namespace rovis::ui
