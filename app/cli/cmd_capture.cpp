// rovis-cli capture: stereo pairs from a live camera into a folder, as the replayed rig
// (rovis --replay), calibrate and detect read them.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include "camera/stereo_calibration.h"
#include "cli/args.h"
#include "cli/commands.h"
#include "common/error.h"
#include "drivers/capture_stereo_camera.h"

namespace rovis::cli {

namespace {
const char* kHelp =
    "usage: rovis-cli capture --camera SRC [--camera-right SRC] --out DIR [options]\n"
    "Records stereo pairs from a live camera: DIR/leftNNNN.png and DIR/rightNNNN.png, the\n"
    "layout rovis --replay DIR and rovis-cli calibrate --dir DIR read. A source is a device\n"
    "index (0), a device path (/dev/video2), a video file or a URL, as OpenCV opens it; without\n"
    "--camera-right, --camera delivers both images side by side (left half first).\n"
    "  --count N          pairs to record (default 1, at most 100000)\n"
    "  --interval-ms MS   time between pairs (default 0: as the camera delivers them)\n"
    "  --calib FILE       calibration of the rig: checked against the image size and copied\n"
    "                     to DIR/calib.yml (leave out to record chessboard pairs)\n"
    "  --size WxH         image size per lens to ask the device for\n"
    "  --fourcc CODE      pixel format to ask the device for, e.g. MJPG\n"
    "Existing pairs in DIR are never replaced: numbering goes on after the highest one.\n";

namespace fs = std::filesystem;

// The highest NNNN of DIR/leftNNNN.png or DIR/rightNNNN.png, 0 when there is none.
int lastIndex(const fs::path& dir) {
  int last = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    for (const std::string prefix : {"left", "right"}) {
      if (n.size() != prefix.size() + 8 || n.rfind(prefix, 0) != 0 || n.substr(n.size() - 4) != ".png") continue;
      const std::string digits = n.substr(prefix.size(), 4);
      if (digits.find_first_not_of("0123456789") == std::string::npos) last = std::max(last, std::stoi(digits));
    }
  }
  return last;
}

// Written under a temporary name and renamed: a pair on disk is always complete.
void writePng(const fs::path& path, const cv::Mat& img) {
  const fs::path tmp = path.string() + ".part.png";
  bool ok = false;
  try {
    ok = cv::imwrite(tmp.string(), img);
  } catch (const cv::Exception&) {
    ok = false;
  }
  std::error_code ec;
  if (ok) fs::rename(tmp, path, ec);
  if (!ok || ec) {
    fs::remove(tmp, ec);
    throw Error(ErrorCode::kFileNotFound, "cannot write " + path.string());
  }
}

}  // namespace

int runCapture(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "--help") {
    std::cout << kHelp;
    return 0;
  }
  const Args a(argv, {"camera", "camera-right", "out", "count", "interval-ms", "calib", "size", "fourcc"}, {});
  drivers::CaptureOptions o;
  o.left = a.str("camera");
  o.right = a.str("camera-right", "");
  o.fourcc = a.str("fourcc", "");
  if (a.has("size")) o.request_size = a.size("size", {0, 0}, 16, 16384);
  const int count = a.integer("count", 1, 1, 100000);
  const int interval_ms = a.integer("interval-ms", 0, 0, 3600000);
  const fs::path dir = a.str("out");
  std::optional<camera::StereoCalibration> calib;
  if (a.has("calib")) calib = camera::loadCalibration(a.str("calib"));
  o.check();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw Error(ErrorCode::kFileNotFound, "cannot create folder " + dir.string());
  if (calib && fs::exists(dir / "calib.yml")) {  // more pairs of the same rig are welcome
    const camera::StereoCalibration held = camera::loadCalibration((dir / "calib.yml").string());
    if (held.P_L != calib->P_L || held.P_R != calib->P_R || held.image_size != calib->image_size)
      throw Error(ErrorCode::kBadArgument, (dir / "calib.yml").string() +
                                               " holds another calibration: record into another folder");
  }

  // OpenCV's video back-ends report a source that does not open on stderr in several lines of
  // their own; the error below names it in one.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  drivers::CaptureStereoCamera cam(o, calib);
  if (calib && !fs::exists(dir / "calib.yml")) camera::saveCalibration(*calib, (dir / "calib.yml").string());
  int next = lastIndex(dir) + 1;
  if (next + count - 1 > 9999) throw Error(ErrorCode::kBadArgument, "more than 9999 pairs in " + dir.string());
  std::printf("recording %d pair(s) of %dx%d from %s%s%s into %s\n", count, cam.imageSize().width,
              cam.imageSize().height, o.left.c_str(), o.right.empty() ? " (side by side)" : " and ",
              o.right.c_str(), dir.string().c_str());
  auto t_next = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i, ++next) {
    if (interval_ms > 0) {
      std::this_thread::sleep_until(t_next);
      t_next += std::chrono::milliseconds(interval_ms);
    }
    const drivers::StereoFrame f = cam.grab();  // a device fault ends the recording, pairs kept
    char name[16];
    std::snprintf(name, sizeof name, "%04d.png", next);
    writePng(dir / ("left" + std::string(name)), f.left);
    writePng(dir / ("right" + std::string(name)), f.right);
    std::printf("pair %s\n", name);
  }
  return 0;
}

}  // namespace rovis::cli
