// The operator window on a recorded rig (drivers/replay_stereo_camera.h) and on a live stereo
// camera (drivers/capture_stereo_camera.h, fed here by two video files): the pairs reach the book
// list, the simulated rig's controls are hidden, and a folder that cannot be replayed or a camera
// that does not open is a clear error before any window opens. Runs after the main window suite.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include <QDockWidget>
#include <QLabel>
#include <QElapsedTimer>
#include <QPlainTextEdit>
#include <QTest>
#include <opencv2/imgcodecs.hpp>

#include "camera/stereo_calibration.h"
#include "common/error.h"
#include "sim/desk_scene.h"
#include "ui/book_list.h"
#include "ui/desk_view_3d.h"
#include "ui/main_window.h"
#include "ui/rig_session.h"
#include "../support/desk_scenes.h"
#include "../support/temp_dir.h"
#include "../support/video.h"

namespace rovis::ui {
namespace {

namespace fs = std::filesystem;

// A rig the head does not move (a recording, a live camera) with scene 6 in view: at least three
// of its four books reach the book list, the simulated rig's panel is hidden, every thread ends
// with the window, and the log holds `log` (unless empty). `ready`, when given, is waited for
// too, and `check` runs on the window before it closes.
void expectBooksOnAStaticRig(const SessionOptions& o, const QString& log,
                             const QString& status = QString(),
                             const std::function<bool(MainWindow&)>& ready = {},
                             const std::function<void(MainWindow&)>& check = {}) {
  auto session = std::make_unique<RigSession>(o);
  EXPECT_FALSE(session->simulated());
  auto window = std::make_unique<MainWindow>(session.get());
  window->resize(1600, 1000);
  window->show();
  (void)QTest::qWaitForWindowExposed(window.get());
  session->start();
  QElapsedTimer t;
  t.start();
  while ((window->bookList()->rowCount() < 3 || (ready && !ready(*window))) && t.elapsed() < 30000)
    QTest::qWait(20);
  EXPECT_GE(window->bookList()->rowCount(), 3);  // scene 6 holds four books
  if (!log.isEmpty()) {
    EXPECT_TRUE(window->logView()->toPlainText().contains(log)) << window->logView()->toPlainText().toStdString();
  }
  if (!status.isEmpty()) {
    const auto* label = window->findChild<QLabel*>("statusMarker");
    ASSERT_NE(label, nullptr);
    while (label->text() != status && t.elapsed() < 30000) QTest::qWait(20);
    EXPECT_EQ(label->text().toStdString(), status.toStdString());
  }
  const auto* rig_dock = window->findChild<QDockWidget*>("dockRig");
  ASSERT_NE(rig_dock, nullptr);
  EXPECT_TRUE(rig_dock->isHidden());
  if (check) check(*window);
  window->close();
  EXPECT_EQ(session->runningThreads(), 0);
}

// A replay folder holding scene 6's pair (with its marker or without) and the rig's calibration;
// the options replay it (quality surface practically off).
SessionOptions replayOfScene6(const fs::path& dir, bool marker) {
  const sim::StereoRender r = rovis::test::renderDesk(6, marker);
  cv::imwrite((dir / "left_0001.png").string(), r.left);
  cv::imwrite((dir / "right_0001.png").string(), r.right);
  camera::saveCalibration(sim::rigCalibration(sim::RigOptions()), (dir / "calib.yml").string());
  SessionOptions o = defaultSessionOptions();
  o.replay_dir = dir.string();
  o.surface_period_ms = 100000;
  return o;
}

TEST(Replay, RecordedPairsReachTheBookList) {
  const rovis::test::TempDir temp("ui_replay");
  const fs::path& dir = temp.path();
  expectBooksOnAStaticRig(replayOfScene6(dir, true), QString());

  SessionOptions bad = defaultSessionOptions();
  bad.replay_dir = (dir / "gone").string();
  EXPECT_THROW(RigSession s(bad), Error);
}

TEST(Replay, ADeskWithoutItsMarkerIsMeasuredInStereo) {
  const rovis::test::TempDir temp("ui_replay_markerless");
  expectBooksOnAStaticRig(replayOfScene6(temp.path(), false), QString(),
                          "Marker: not in view, desk measured in stereo");
}

// A recording calibrated by chessboards alone: the world is the left camera's frame, whose Z is
// the optical axis. The 3D view draws the desk the chain measured, with its normal as "up", not
// the simulator's layout in a world where it does not lie.
TEST(Replay, TheDeskViewStandsOnTheMeasuredDeskInACameraFrameWorld) {
  for (const bool marker : {true, false}) {
    const rovis::test::TempDir temp(marker ? "ui_replay_camframe" : "ui_replay_camframe_nomarker");
    const SessionOptions o = replayOfScene6(temp.path(), marker);
    cv::Matx44d world_from_left;
    const camera::StereoCalibration cam =
        sim::rigCalibration(sim::RigOptions()).inLeftCameraFrame(&world_from_left);
    camera::saveCalibration(cam, (temp.path() / "calib.yml").string());
    // The desk's up (robot base +Z) in the left camera's frame.
    const cv::Vec3d up(world_from_left(2, 0), world_from_left(2, 1), world_from_left(2, 2));
    expectBooksOnAStaticRig(
        o, QString(), QString(), [](MainWindow& w) { return w.deskView()->hasMeasuredDesk(); },
        [&](MainWindow& w) {
          const DeskView3D* v = w.deskView();
          ASSERT_TRUE(v->hasMeasuredDesk()) << "marker " << marker;
          const cv::Vec3d n = v->measuredDesk()->n;
          EXPECT_GT(n.dot(up), std::cos(3 * CV_PI / 180)) << "marker " << marker << ": " << n << " against " << up;
          // The view is upright on it: its "up" leans the desk's way, not along the optical axis.
          EXPECT_GT(v->viewUp().dot(up), 0.5) << "marker " << marker;
        });
  }
}

TEST(Capture, LivePairsReachTheBookList) {
  const rovis::test::TempDir dir("ui_capture");
  const sim::RigOptions rig;
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(6), rig, {}, {}, 6);
  ASSERT_TRUE(rovis::test::writeMjpeg(dir.file("l.avi"), r.left, 40));
  ASSERT_TRUE(rovis::test::writeMjpeg(dir.file("r.avi"), r.right, 40));
  camera::saveCalibration(sim::rigCalibration(rig), dir.file("calib.yml"));

  SessionOptions o = defaultSessionOptions();
  drivers::CaptureOptions c;
  c.left = dir.file("l.avi");
  c.right = dir.file("r.avi");
  o.capture = c;
  o.capture_calibration = dir.file("calib.yml");
  o.surface_period_ms = 100000;
  expectBooksOnAStaticRig(o, "Live camera: " + QString::fromStdString(c.left) + " and ");

  SessionOptions bad = o;
  bad.capture->left = dir.file("gone.avi");
  EXPECT_THROW(RigSession s(bad), Error);
  SessionOptions no_calib = o;
  no_calib.capture_calibration = dir.file("gone.yml");
  EXPECT_THROW(RigSession s(no_calib), Error);
}

}  // namespace
}  // namespace rovis::ui
