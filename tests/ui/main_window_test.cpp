// The operator window on the simulated rig, as the operator uses it: books appear, keyboard-only
// selection and confirmation, scanning mode, the surface, the 3D view, overlays, the German
// translation, settings, the live rate, and a clean shutdown of every thread. One window for
// the whole suite (in this order); the last test closes it.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <set>

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSettings>
#include <QTest>

#include "ui/book_list.h"
#include "ui/book_selection.h"
#include "ui/control_panels.h"
#include "ui/desk_view_3d.h"
#include "ui/fps_probe.h"
#include "ui/main_window.h"
#include "ui/rig_session.h"
#include "ui/surface_view.h"

namespace rovis::ui {
namespace {

struct Harness {
  std::unique_ptr<RigSession> session;
  std::unique_ptr<MainWindow> window;
  std::vector<FetchRequest> requests;
};

Harness& h() {
  static Harness* harness = [] {
    auto* x = new Harness;
    SessionOptions o = defaultSessionOptions();
    o.camera.scene_seed = 6;  // four books on the desk, all found at 500 lx
    o.surface_period_ms = 1000;
    x->session = std::make_unique<RigSession>(o);
    x->window = std::make_unique<MainWindow>(x->session.get());
    QObject::connect(x->window.get(), &MainWindow::fetchRequested,
                     [x](const FetchRequest& r) { x->requests.push_back(r); });
    x->window->resize(1600, 1000);
    x->window->show();
    x->window->activateWindow();
    (void)QTest::qWaitForWindowExposed(x->window.get());
    x->session->start();
    return x;
  }();
  return *harness;
}

bool waitFor(const std::function<bool()>& done, int timeout_ms) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > timeout_ms) return false;
    QTest::qWait(20);
  }
  return true;
}

void key(int k) { QTest::keyClick(h().window.get(), static_cast<Qt::Key>(k)); }

TEST(MainWindow, BooksAppearInTheListOnTheSimulatedRig) {
  Harness& x = h();
  QElapsedTimer t;
  t.start();
  ASSERT_TRUE(waitFor([&] { return x.window->bookList()->rowCount() >= 2; }, 30000))
      << "rows: " << x.window->bookList()->rowCount();
  std::printf("books in the list after %.1f s: %d\n", t.elapsed() / 1000.0,
              x.window->bookList()->rowCount());
  EXPECT_GT(x.window->leftView()->resultsShown(), 0u);
  EXPECT_GT(x.window->leftView()->framesShown(), 0u);
}

TEST(MainWindow, KeyboardSelectionAndConfirmationEmitTheListsBook) {
  Harness& x = h();
  BookSelection* sel = x.window->selection();
  key(Qt::Key_Escape);
  EXPECT_EQ(sel->current(), -1);
  key(Qt::Key_N);
  ASSERT_GE(sel->current(), 1);
  const int first = sel->current();
  key(Qt::Key_N);
  const int second = sel->current();
  EXPECT_NE(second, first);
  key(Qt::Key_P);
  EXPECT_EQ(sel->current(), first);
  // The list shows the same book selected.
  BookList* list = x.window->bookList();
  const auto rows = list->selectionModel()->selectedRows();
  ASSERT_EQ(rows.size(), 1);
  const int row = rows.first().row();
  EXPECT_EQ(list->idAt(row), first);
  const double list_x_mm = list->item(row, 1)->text().toDouble();
  const double list_y_mm = list->item(row, 2)->text().toDouble();
  const double list_psi = list->item(row, 4)->text().toDouble();
  x.requests.clear();
  key(Qt::Key_Return);
  ASSERT_EQ(x.requests.size(), 1u);
  const FetchRequest& r = x.requests.back();
  EXPECT_EQ(r.id, first);
  EXPECT_NEAR(r.position_m[0] * 1000, list_x_mm, 5.0);  // the list may show a newer frame
  EXPECT_NEAR(r.position_m[1] * 1000, list_y_mm, 5.0);
  EXPECT_NEAR(r.psi_deg, list_psi, 2.0);
  // ... and the pose is the selection's book, exactly.
  const TrackedBook* b = sel->currentBook();
  ASSERT_TRUE(b);
  EXPECT_LT(cv::norm(r.position_m - b->book.frame.origin), 0.005);
  EXPECT_NE(x.window->logView()->toPlainText().indexOf("Fetch request"), -1);
  key(Qt::Key_Escape);
  EXPECT_EQ(sel->current(), -1);
  x.requests.clear();
  key(Qt::Key_Return);  // nothing selected: nothing sent
  EXPECT_TRUE(x.requests.empty());
}

TEST(MainWindow, ScanningModeStepsAndOneKeyConfirms) {
  Harness& x = h();
  BookSelection* sel = x.window->selection();
  ASSERT_GE(sel->books().size(), 2u);
  sel->setScanInterval(300);
  std::vector<int> seen;
  auto c = QObject::connect(sel, &BookSelection::currentChanged, [&](int id) { seen.push_back(id); });
  key(Qt::Key_Space);  // the single switch: start scanning
  EXPECT_TRUE(sel->scanning());
  // Three steps take 0.9 s on the 300 ms timer; a loaded machine may delay the GUI thread's
  // timer events, so wait for them up to 4 s.
  waitFor([&] { return seen.size() >= 3; }, 4000);
  QObject::disconnect(c);
  EXPECT_GE(seen.size(), 3u) << "the highlight steps on the timer";
  const int highlighted = sel->current();
  ASSERT_GE(highlighted, 1);
  x.requests.clear();
  key(Qt::Key_Space);  // the same switch confirms
  ASSERT_EQ(x.requests.size(), 1u);
  EXPECT_EQ(x.requests[0].id, highlighted);
  EXPECT_FALSE(sel->scanning());
  key(Qt::Key_Escape);
}

// A book that another book lies on: the operator is told before confirming (the arm has to
// move the upper one first).
TEST(FetchPanel, SaysWhenTheBookLiesUnderAnother) {
  FetchPanel panel;
  TrackedBook book;
  book.id = 3;
  book.book.frame.origin = cv::Vec3d(0.6, -0.17, 0.05);
  auto text = [&] {
    QString all;
    for (const QLabel* l : panel.findChildren<QLabel*>()) all += l->text();
    return all;
  };
  panel.showSelection(&book);
  EXPECT_TRUE(text().contains("Book 3")) << text().toStdString();
  EXPECT_FALSE(text().contains("under another book")) << text().toStdString();
  book.book.under_another = true;
  panel.showSelection(&book);
  EXPECT_TRUE(text().contains("under another book")) << text().toStdString();
}

TEST(MainWindow, SurfaceViewUpdatesAndAClickSetsTheThresholds) {
  Harness& x = h();
  SurfaceView* s = x.window->surfaceView();
  ASSERT_TRUE(waitFor([&] { return s->updates() >= 2; }, 60000)) << "updates: " << s->updates();
  const QPoint at = s->toWidget(120, 60).toPoint();
  QTest::mouseClick(s, Qt::LeftButton, {}, at);
  EXPECT_NEAR(x.window->thresholdPanel()->cannyHigh(), 120, 3);
  EXPECT_NEAR(x.window->thresholdPanel()->hough(), 60, 2);
  ASSERT_TRUE(waitFor([&] { return x.session->latest().canny_high == x.window->thresholdPanel()->cannyHigh(); },
                      10000));
  x.session->setThresholds(70, 40);
  x.window->thresholdPanel()->setThresholds(70, 40);
}

TEST(MainWindow, DeskViewRendersANonEmptyImage) {
  Harness& x = h();
  DeskView3D* v = x.window->deskView();
  ASSERT_TRUE(waitFor([&] { return v->bookActors() >= 2 && v->renders() > 0; }, 20000));
  const QImage img = v->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  ASSERT_FALSE(img.isNull());
  ASSERT_GT(img.width(), 50);
  // The desk (wood), books (blue), the frustum (yellow) over a grey-blue gradient: many colours,
  // and wood-coloured pixels in the middle.
  std::set<QRgb> colours;
  int wood = 0;
  for (int y = 0; y < img.height(); y += 2)
    for (int xx = 0; xx < img.width(); xx += 2) {
      const QRgb p = img.pixel(xx, y);
      colours.insert(p);
      if (qRed(p) > qBlue(p) + 40 && qRed(p) > 90) ++wood;
    }
  EXPECT_GT(colours.size(), 50u);
  EXPECT_GT(wood, 200) << "no desk in the 3D view";
  img.save(QString::fromUtf8(ROVIS_UI_TEST_OUT) + "/desk_view_3d.png");
}

TEST(MainWindow, TogglingOverlaysChangesTheImage) {
  Harness& x = h();
  ImageView* v = x.window->leftView();
  QAction* lines = x.window->layerAction(MainWindow::Layer::kLines);
  QAction* books = x.window->layerAction(MainWindow::Layer::kBooks);
  // No events are processed between the grabs: the same frame each time.
  const QImage a = v->grab().toImage();
  lines->toggle();
  const QImage b = v->grab().toImage();
  books->toggle();
  const QImage c = v->grab().toImage();
  books->toggle();
  lines->toggle();
  const QImage d = v->grab().toImage();
  EXPECT_NE(a, b) << "Hough lines layer";
  EXPECT_NE(b, c) << "books layer";
  EXPECT_EQ(a, d) << "both layers back on: the first picture";
  x.window->layerAction(MainWindow::Layer::kEdges)->setChecked(true);
  const QImage e = v->grab().toImage();
  EXPECT_NE(a, e) << "Canny edges layer";
  x.window->layerAction(MainWindow::Layer::kEdges)->setChecked(false);
}

TEST(MainWindow, GermanTranslationLoads) {
  Harness& x = h();
  ASSERT_TRUE(x.window->setLanguage("de"));
  QCoreApplication::processEvents();
  const QList<QPushButton*> buttons = x.window->findChildren<QPushButton*>("fetchButton");
  ASSERT_EQ(buttons.size(), 1);
  EXPECT_EQ(buttons[0]->text(), QString::fromUtf8("Dieses Buch holen"));
  bool books_dock = false;
  for (QDockWidget* d : x.window->findChildren<QDockWidget*>())
    books_dock |= d->windowTitle() == QString::fromUtf8("Bücher");
  EXPECT_TRUE(books_dock);
  EXPECT_EQ(x.window->layerAction(MainWindow::Layer::kLines)->text(), QString::fromUtf8("Hough-Geraden"));
  EXPECT_FALSE(x.window->setLanguage("xx"));
  ASSERT_TRUE(x.window->setLanguage("en"));
  QCoreApplication::processEvents();
  EXPECT_EQ(buttons[0]->text(), QString("Fetch this book"));
}

TEST(MainWindow, SettingsPersist) {
  Harness& x = h();
  x.window->layerAction(MainWindow::Layer::kCandidates)->setChecked(true);
  x.window->setLanguage("de");
  x.window->saveSettings();
  x.window->layerAction(MainWindow::Layer::kCandidates)->setChecked(false);
  x.window->setLanguage("en");
  x.window->restoreSettings();
  EXPECT_TRUE(x.window->layerAction(MainWindow::Layer::kCandidates)->isChecked());
  EXPECT_EQ(x.window->language(), "de");
  QSettings s;
  EXPECT_EQ(s.value("thresholds/canny_high").toInt(), x.window->thresholdPanel()->cannyHigh());
  EXPECT_TRUE(s.contains("window/state"));
  x.window->layerAction(MainWindow::Layer::kCandidates)->setChecked(false);
  x.window->setLanguage("en");
}

TEST(MainWindow, HighContrastThemeAndScreenshots) {
  Harness& x = h();
  const QString out = QString::fromUtf8(ROVIS_UI_TEST_OUT);
  x.window->selection()->next();
  QTest::qWait(300);
  EXPECT_TRUE(x.window->grab().save(out + "/main-window.png"));
  x.window->setHighContrast(true);
  QTest::qWait(600);
  EXPECT_EQ(qApp->palette().color(QPalette::Window), QColor(Qt::black));
  EXPECT_TRUE(x.window->grab().save(out + "/main-window-high-contrast.png"));
  x.window->setHighContrast(false);
  x.window->selection()->cancel();
}

TEST(MainWindow, LiveViewRate) {
  Harness& x = h();
  FpsProbe probe(x.window.get(), x.session.get(), 4.0);
  bool done = false;
  QObject::connect(&probe, &FpsProbe::finished, [&](double, double) { done = true; });
  probe.start();
  ASSERT_TRUE(waitFor([&] { return done; }, 60000));
  // A loose bound: the machine is shared; the figures are printed for the record.
  EXPECT_GT(probe.openLoopFps(), 3.0);
  EXPECT_GT(probe.closedLoopFps(), 1.0);
  EXPECT_GT(probe.openLoopResults(), 0.5);
  x.session->setClosedLoop(false);
}

TEST(MainWindow, ClosingStopsEveryThread) {
  Harness& x = h();
  ASSERT_EQ(x.session->runningThreads(), 4);
  QElapsedTimer t;
  t.start();
  x.window->close();
  EXPECT_EQ(x.session->runningThreads(), 0);
  std::printf("threads stopped in %lld ms\n", static_cast<long long>(t.elapsed()));
  // Queued results that arrive after the shutdown change nothing and nothing crashes.
  const auto shown = x.window->leftView()->resultsShown();
  QTest::qWait(300);
  EXPECT_EQ(x.window->leftView()->resultsShown(), shown);
  x.window.reset();
  x.session.reset();
}

}  // namespace
}  // namespace rovis::ui
