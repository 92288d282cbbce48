// GUI tests run in one process with one QApplication (an xcb display: see run_under_x.sh).
#include <gtest/gtest.h>

#include <QApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>

#include "ui/desk_view_3d.h"

int main(int argc, char** argv) {
  rovis::ui::setDefaultSurfaceFormat();
  QStandardPaths::setTestModeEnabled(true);  // settings go to a test location, not the user's
  QApplication app(argc, argv);
  // ... and to one of this process's own: two runs at once (a clean-clone CI beside a
  // developer's build) would otherwise share the test location and see each other's language.
  QTemporaryDir settings_dir;
  if (settings_dir.isValid()) {
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings_dir.path());
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings_dir.path());
  }
  QApplication::setOrganizationName("ROVIS-test");
  QApplication::setApplicationName("rovis-ui-test");
  QSettings().clear();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
