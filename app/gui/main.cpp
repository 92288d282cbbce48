// rovis: the operator application on the simulated rig. Parses options, wires the rig session
// to the main window, runs the event loop.
#include <cstdio>

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QSettings>
#include <QTimer>

#include "ui/book_selection.h"
#include "ui/desk_view_3d.h"
#include "ui/fps_probe.h"
#include "ui/main_window.h"
#include "ui/rig_session.h"
#include "ui/theme.h"

int main(int argc, char** argv) {
  rovis::ui::setDefaultSurfaceFormat();  // before the QApplication (VTK needs OpenGL 3.2 core)
  QApplication app(argc, argv);
  QApplication::setOrganizationName("ROVIS");
  QApplication::setApplicationName("rovis-desk");

  QCommandLineParser p;
  p.setApplicationDescription("ROVIS desk operator application (simulated stereo rig)");
  p.addHelpOption();
  QCommandLineOption seed("seed", "scene seed (default 6: four books)", "N", "6");
  QCommandLineOption lux("lux", "illuminance of the simulated desk (default 500)", "LUX", "500");
  QCommandLineOption closed("closed-loop", "start with the closed loop on");
  QCommandLineOption contrast("high-contrast", "start in the high-contrast theme");
  QCommandLineOption lang("lang", "interface language: en or de", "CODE");
  QCommandLineOption shot("screenshot", "save a screenshot of the window after --after ms, then quit", "PNG");
  QCommandLineOption after("after", "delay before the screenshot (default 8000)", "MS", "8000");
  QCommandLineOption select("select", "with --screenshot: highlight the next book N times", "N", "0");
  QCommandLineOption fps("measure-fps", "measure the live view rate, open then closed loop, S seconds each; then quit", "S");
  QCommandLineOption fresh("no-settings", "ignore saved settings (layout, thresholds, language)");
  for (const auto& o : {seed, lux, closed, contrast, lang, shot, after, select, fps, fresh}) p.addOption(o);
  p.process(app);

  if (p.isSet(fresh)) {
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, QDir::tempPath() + "/rovis-no-settings");
    QSettings().clear();
  }
  rovis::ui::SessionOptions o = rovis::ui::defaultSessionOptions();
  o.camera.scene_seed = p.value(seed).toULongLong();
  o.camera.light.lux = p.value(lux).toDouble();
  o.closed_loop = p.isSet(closed);
  rovis::ui::applyTheme(app, false);
  rovis::ui::RigSession session(o);
  rovis::ui::MainWindow window(&session);
  if (p.isSet(closed)) window.setClosedLoop(true);  // over the saved setting
  if (p.isSet(lang)) window.setLanguage(p.value(lang));
  if (p.isSet(contrast)) window.setHighContrast(true);
  window.resize(1600, 1000);
  window.show();
  session.start();

  if (p.isSet(shot)) {
    const QString path = p.value(shot);
    const int n = p.value(select).toInt();
    QTimer::singleShot(p.value(after).toInt(), &window, [&window, path, n] {
      for (int i = 0; i < n; ++i) window.selection()->next();
      QTimer::singleShot(500, &window, [&window, path] {
        QDir().mkpath(QFileInfo(path).absolutePath());
        const bool ok = window.grab().save(path);
        std::printf("%s %s\n", ok ? "saved" : "could not save", qPrintable(path));
        window.close();
      });
    });
  }
  rovis::ui::FpsProbe probe(&window, &session, p.value(fps).toDouble());
  if (p.isSet(fps)) {
    QObject::connect(&probe, &rovis::ui::FpsProbe::finished, &window, &QWidget::close);
    probe.start();
  }
  QObject::connect(&window, &rovis::ui::MainWindow::fetchRequested, [](const rovis::ui::FetchRequest& r) {
    std::printf("fetch book %d at (%.4f, %.4f, %.4f) m, psi %.2f deg\n", r.id, r.position_m[0],
                r.position_m[1], r.position_m[2], r.psi_deg);
    std::fflush(stdout);
  });
  return app.exec();
}
