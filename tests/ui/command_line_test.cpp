// rovis's command line, as a process: bad options and devices that cannot be used end the start
// with one clear line on stderr and a non-zero exit, before any window opens.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "camera/stereo_calibration.h"
#include "sim/desk_scene.h"
#include "../support/temp_dir.h"

namespace rovis::ui {
namespace {

struct Run {
  int code = -1;
  std::string err;
};

Run rovis(const test::TempDir& dir, const std::string& args) {
  const std::string err = dir.file("stderr.txt");
  const std::string cmd = std::string(ROVIS_APP) + " --no-settings " + args + " >/dev/null 2>" + err;
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(err);
  std::stringstream ss;
  ss << f.rdbuf();
  // Qt's own notice about XDG_RUNTIME_DIR under a bare X server is not ours.
  std::istringstream lines(ss.str());
  for (std::string line; std::getline(lines, line);)
    if (line.find("XDG_RUNTIME_DIR") == std::string::npos) r.err += line + "\n";
  return r;
}

void expectOneLine(const Run& r, int code, const std::string& fragment) {
  EXPECT_EQ(r.code, code) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

TEST(CommandLine, BadCameraAndReplayOptionsFailWithOneLine) {
  const test::TempDir dir("ui_cmdline");
  camera::saveCalibration(sim::rigCalibration({}), dir.file("calib.yml"));
  expectOneLine(rovis(dir, "--camera 0"), 2, "--camera-calib");
  expectOneLine(rovis(dir, "--camera-right 1"), 2, "need --camera");
  expectOneLine(rovis(dir, "--camera 0 --replay " + dir.path().string()), 2, "exclude each other");
  expectOneLine(rovis(dir, "--camera 0 --camera-calib " + dir.file("calib.yml") + " --camera-size 12x"), 2,
                "--camera-size");
  expectOneLine(rovis(dir, "--replay " + dir.path().string() + " --replay-interval 0"), 2, "--replay-interval");
  // A source that does not open, a calibration that is not there, a folder without pairs.
  expectOneLine(rovis(dir, "--camera " + dir.file("missing.avi") + " --camera-calib " + dir.file("calib.yml")),
                1, "cannot open");
  expectOneLine(rovis(dir, "--camera " + dir.file("missing.avi") + " --camera-calib " + dir.file("gone.yml")),
                1, "gone.yml");
  expectOneLine(rovis(dir, "--replay " + dir.path().string()), 1, "no stereo pairs");
}

}  // namespace
}  // namespace rovis::ui
