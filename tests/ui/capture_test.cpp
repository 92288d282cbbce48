// The operator window on a live stereo camera (drivers/capture_stereo_camera.h), fed here by two
// video files: the pairs reach the book list, the simulated rig's controls are hidden, and a
// camera that does not open is a clear error before any window opens.
#include <gtest/gtest.h>

#include <QDockWidget>
#include <QPlainTextEdit>
#include <QElapsedTimer>
#include <QTest>
#include <opencv2/videoio.hpp>

#include "camera/stereo_calibration.h"
#include "common/error.h"
#include "sim/desk_scene.h"
#include "ui/book_list.h"
#include "ui/main_window.h"
#include "ui/rig_session.h"
#include "../support/temp_dir.h"

namespace rovis::ui {
namespace {

TEST(Capture, LivePairsReachTheBookList) {
  const rovis::test::TempDir dir("ui_capture");
  const sim::RigOptions rig;
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(6), rig, {}, {}, 6);
  for (const auto& [name, img] : {std::pair<std::string, cv::Mat>{"l.avi", r.left}, {"r.avi", r.right}}) {
    cv::VideoWriter w(dir.file(name), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                      img.size());
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 40; ++i) w.write(img);
  }
  camera::saveCalibration(sim::rigCalibration(rig), dir.file("calib.yml"));

  SessionOptions o = defaultSessionOptions();
  drivers::CaptureOptions c;
  c.left = dir.file("l.avi");
  c.right = dir.file("r.avi");
  o.capture = c;
  o.capture_calibration = dir.file("calib.yml");
  o.surface_period_ms = 100000;
  auto session = std::make_unique<RigSession>(o);
  EXPECT_FALSE(session->simulated());
  auto window = std::make_unique<MainWindow>(session.get());
  window->resize(1600, 1000);
  window->show();
  (void)QTest::qWaitForWindowExposed(window.get());
  session->start();
  QElapsedTimer t;
  t.start();
  while (window->bookList()->rowCount() < 3 && t.elapsed() < 30000) QTest::qWait(20);
  EXPECT_GE(window->bookList()->rowCount(), 3);  // scene 6 holds four books
  EXPECT_TRUE(window->logView()->toPlainText().contains("Live camera: " + QString::fromStdString(c.left) + " and "))
      << window->logView()->toPlainText().toStdString();
  const auto* rig_dock = window->findChild<QDockWidget*>("dockRig");
  ASSERT_NE(rig_dock, nullptr);
  EXPECT_TRUE(rig_dock->isHidden());
  window->close();
  EXPECT_EQ(session->runningThreads(), 0);
  window.reset();
  session.reset();

  SessionOptions bad = o;
  bad.capture->left = dir.file("gone.avi");
  EXPECT_THROW(RigSession s(bad), Error);
  SessionOptions no_calib = o;
  no_calib.capture_calibration = dir.file("gone.yml");
  EXPECT_THROW(RigSession s(no_calib), Error);
}

}  // namespace
}  // namespace rovis::ui
