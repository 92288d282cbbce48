// The operator window on a recorded rig (drivers/replay_stereo_camera.h): the recorded pairs
// reach the book list, the simulated rig's controls are hidden, and a folder that cannot be
// replayed is a clear error before any window opens. Runs after the main window suite.
#include <gtest/gtest.h>

#include <filesystem>

#include <QDockWidget>
#include <QElapsedTimer>
#include <QTest>
#include <opencv2/imgcodecs.hpp>

#include "camera/stereo_calibration.h"
#include "common/error.h"
#include "sim/desk_scene.h"
#include "ui/book_list.h"
#include "ui/main_window.h"
#include "ui/rig_session.h"
#include "../support/temp_dir.h"

namespace rovis::ui {
namespace {

namespace fs = std::filesystem;

TEST(Replay, RecordedPairsReachTheBookList) {
  const rovis::test::TempDir temp("ui_replay");
  const fs::path& dir = temp.path();
  const sim::RigOptions rig;
  const sim::StereoRender r = sim::renderStereo(sim::generateScene(6), rig, {}, {}, 6);
  cv::imwrite((dir / "left_0001.png").string(), r.left);
  cv::imwrite((dir / "right_0001.png").string(), r.right);
  camera::saveCalibration(sim::rigCalibration(rig), (dir / "calib.yml").string());

  SessionOptions o = defaultSessionOptions();
  o.replay_dir = dir.string();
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
  const auto* rig_dock = window->findChild<QDockWidget*>("dockRig");
  ASSERT_NE(rig_dock, nullptr);
  EXPECT_TRUE(rig_dock->isHidden());
  window->close();
  EXPECT_EQ(session->runningThreads(), 0);
  window.reset();
  session.reset();

  SessionOptions bad = defaultSessionOptions();
  bad.replay_dir = (dir / "gone").string();
  EXPECT_THROW(RigSession s(bad), Error);
}

}  // namespace
}  // namespace rovis::ui
