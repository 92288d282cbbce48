// GUI tests run in one process with one QApplication (an xcb display: see run_under_x.sh).
#include <gtest/gtest.h>

#include <QApplication>
#include <QSettings>
#include <QStandardPaths>

#include "ui/desk_view_3d.h"

int main(int argc, char** argv) {
  rovis::ui::setDefaultSurfaceFormat();
  QStandardPaths::setTestModeEnabled(true);  // settings go to a test location, not the user's
  QApplication app(argc, argv);
  QApplication::setOrganizationName("ROVIS-test");
  QApplication::setApplicationName("rovis-ui-test");
  QSettings().clear();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
