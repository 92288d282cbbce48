// rovis: the operator application on the simulated rig. Parses options, wires the rig session
// to the main window, runs the event loop.
#include <cstdio>
#include <memory>

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QSettings>
#include <QTimer>
#include <opencv2/core/utils/logger.hpp>

#include "common/error.h"
#include "common/image_file.h"
#include "common/image_pairs.h"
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
  p.setApplicationDescription("ROVIS desk operator application (simulated stereo rig, a recorded one, or a live stereo camera)");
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
  QCommandLineOption replay("replay", "replay recorded stereo pairs DIR/leftNAME, DIR/rightNAME (or DIR/left/NAME, DIR/right/NAME) with DIR/calib.yml instead of the simulated rig", "DIR");
  QCommandLineOption replay_calib("replay-calib", "calibration of the replayed pairs (default DIR/calib.yml)", "FILE");
  QCommandLineOption replay_interval("replay-interval", "time between replayed pairs (default 50)", "MS", "50");
  QCommandLineOption cam("camera", "a live stereo camera: the left lens' source (device index, /dev/videoN, file or URL), or one source delivering both images side by side", "SRC");
  QCommandLineOption cam_right("camera-right", "the right lens' source (without it --camera is side by side)", "SRC");
  QCommandLineOption cam_calib("camera-calib", "calibration of the live camera (required with --camera)", "FILE");
  QCommandLineOption cam_size("camera-size", "image size per lens to ask the device for", "WxH");
  QCommandLineOption cam_fourcc("camera-fourcc", "pixel format to ask the device for, e.g. MJPG", "CODE");
  for (const auto& o : {seed, lux, closed, contrast, lang, shot, after, select, fps, fresh, replay, replay_calib, replay_interval,
                        cam, cam_right, cam_calib, cam_size, cam_fourcc})
    p.addOption(o);
  p.process(app);

  if (p.isSet(fresh)) {
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, QDir::tempPath() + "/rovis-no-settings");
    QSettings().clear();
  }
  rovis::ui::SessionOptions o = rovis::ui::defaultSessionOptions();
  o.camera.scene_seed = p.value(seed).toULongLong();
  o.camera.light.lux = p.value(lux).toDouble();
  o.closed_loop = p.isSet(closed);
  if (p.isSet(replay)) {
    o.replay_dir = p.value(replay).toStdString();
    o.replay.calibration = p.value(replay_calib).toStdString();
    bool ok = false;
    const int ms = p.value(replay_interval).toInt(&ok);
    if (!ok || ms < 1 || ms > 60000) {
      std::fprintf(stderr, "rovis: --replay-interval must be 1 to 60000 ms\n");
      return 2;
    }
    o.camera_interval_ms = ms;
    // A recording of JPEG files (its first pair, listed as the replay lists them): their chroma
    // is sharpened for the edges, as rovis-cli does. A folder the replay cannot use is reported
    // when the session starts.
    try {
      const rovis::ImagePairListing l =
          rovis::listImagePairs(o.replay_dir, o.replay.left_prefix, o.replay.right_prefix);
      o.chain.boundary.jpeg_chroma = !l.pairs.empty() && rovis::isJpegFile(l.pairs.front().left);
    } catch (const rovis::Error&) {
    }
  }
  if (p.isSet(cam) && p.isSet(replay)) {
    std::fprintf(stderr, "rovis: --camera and --replay exclude each other\n");
    return 2;
  }
  if (!p.isSet(cam) && (p.isSet(cam_right) || p.isSet(cam_calib) || p.isSet(cam_size) || p.isSet(cam_fourcc))) {
    std::fprintf(stderr, "rovis: --camera-right, --camera-calib, --camera-size and --camera-fourcc need --camera\n");
    return 2;
  }
  if (p.isSet(cam)) {
    if (!p.isSet(cam_calib)) {
      std::fprintf(stderr, "rovis: --camera needs --camera-calib FILE (rovis-cli calibrate makes one)\n");
      return 2;
    }
    rovis::drivers::CaptureOptions c;
    c.left = p.value(cam).toStdString();
    c.right = p.value(cam_right).toStdString();
    c.fourcc = p.value(cam_fourcc).toStdString();
    if (p.isSet(cam_size)) {
      const QStringList wh = p.value(cam_size).toLower().split('x');
      bool okw = false, okh = false;
      if (wh.size() == 2) c.request_size = {wh[0].toInt(&okw), wh[1].toInt(&okh)};
      if (!okw || !okh || c.request_size.width < 16 || c.request_size.height < 16) {
        std::fprintf(stderr, "rovis: --camera-size must be WxH, e.g. 1280x720\n");
        return 2;
      }
    }
    o.capture = c;
    // A camera that sends JPEG frames (MJPG) halves their chroma's resolution: sharpened for the
    // edges as rovis-cli does for JPEG files (segmentation::BoundaryOptions::jpeg_chroma).
    QString fourcc = QString::fromStdString(c.fourcc).toUpper();
    o.chain.boundary.jpeg_chroma = fourcc == "MJPG" || fourcc == "JPEG";
    o.capture_calibration = p.value(cam_calib).toStdString();
  }
  rovis::ui::applyTheme(app, false);
  std::unique_ptr<rovis::ui::RigSession> session_ptr;
  // OpenCV's video back-ends report a source that does not open in several lines of their own;
  // the error below names it in one. Their later messages (a device timing out) are kept.
  const auto cv_log = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  try {
    session_ptr = std::make_unique<rovis::ui::RigSession>(o);
  } catch (const rovis::Error& e) {
    std::fprintf(stderr, "rovis: %s\n", e.what());
    return 1;
  }
  cv::utils::logging::setLogLevel(cv_log);
  rovis::ui::RigSession& session = *session_ptr;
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
