#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../support/chessboard.h"
#include "../support/temp_dir.h"
#include "../support/video.h"

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The number after `key` in demo's output (its summary line: "found N of M books (P %), F of D
// detections false, mean position error E mm, ..."), or -1 without it.
double demoFigure(const std::string& out, const std::string& key) {
  const auto at = out.find(key);
  return at == std::string::npos ? -1.0 : std::stod(out.substr(at + key.size()));
}

class Cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = std::make_unique<rovis::test::TempDir>("cli_test");
    dir_ = temp_->path();
    const CliRun r = run("simulate --seed 3 --lux 500 --out " + (dir_ / "scene").string());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { temp_.reset(); }

  static CliRun run(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = std::string(ROVIS_CLI) + " " + args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  static std::string scene(const std::string& f) { return (dir_ / "scene" / f).string(); }
  static std::string tmp(const std::string& f) { return (dir_ / f).string(); }
  static std::string stereoArgs() {
    return "--calib " + scene("calib.yml") + " --left " + scene("left.png") + " --right " + scene("right.png");
  }
  // A bad-input run: non-zero exit, exactly one line on stderr mentioning `fragment`.
  static void expectCleanFailure(const std::string& args, const std::string& fragment) {
    const CliRun r = run(args);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err;
  }
  // The same demo run without and with one of the chain's switches (`flag`); both must succeed.
  struct DemoPair {
    CliRun with, without;
  };
  static DemoPair demoWithAndWithout(const std::string& args, const std::string& flag) {
    DemoPair p{run("demo " + args), run("demo " + args + " " + flag)};
    EXPECT_EQ(p.with.code, 0) << p.with.err;
    EXPECT_EQ(p.without.code, 0) << p.without.err;
    return p;
  }
  static std::unique_ptr<rovis::test::TempDir> temp_;
  static fs::path dir_;
};

std::unique_ptr<rovis::test::TempDir> Cli::temp_;
fs::path Cli::dir_;

TEST_F(Cli, SimulateWritesTheScene) {
  for (const char* f : {"left.png", "right.png", "calib.yml", "truth.json", "desk.yml"})
    EXPECT_TRUE(fs::exists(scene(f))) << f;
  const cv::Mat l = cv::imread(scene("left.png"));
  EXPECT_EQ(l.cols, 1024);
  EXPECT_EQ(l.rows, 768);
  const auto truth = nlohmann::json::parse(slurp(scene("truth.json")));
  EXPECT_GE(truth["books"].size(), 1u);
}

TEST_F(Cli, DemoPrintsPosesAndDiagnosis) {
  // Scene 88 at 500 lx: one book without a candidate outline and one false detection inside it
  // (docs/paper-notes.md, "Open problems"); both must be named. (Scene 31 was that example
  // until the twenty-first session found its book.)
  const CliRun r = run("demo --seed 88 --scenes 1 --diagnose");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("scene 88 (500 lx)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("summary over 1 scene(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("where the books that had to be found went:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("what the false detections are:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not found: no candidate outline"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("is no book: inside a book"), std::string::npos) << r.out;
  const CliRun bad = run("demo --scenes 0");
  EXPECT_NE(bad.code, 0);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

TEST_F(Cli, DemoWithoutTheMarkerAndOfTheLeftImageAlone) {
  // Scene 11: all four books are found in stereo with the desk measured there, and in the left
  // image alone (the 2D recognition of detect --left).
  const CliRun stereo = run("demo --seed 11 --scenes 1 --no-marker");
  ASSERT_EQ(stereo.code, 0) << stereo.err;
  EXPECT_NE(stereo.out.find("desk measured in stereo in 1 scene(s)"), std::string::npos) << stereo.out;
  EXPECT_NE(stereo.out.find("found 4 of 4 books"), std::string::npos) << stereo.out;
  const CliRun left = run("demo --seed 11 --scenes 1 --no-marker --left-only --diagnose");
  ASSERT_EQ(left.code, 0) << left.err;
  EXPECT_NE(left.out.find("where the books that had to be found went:"), std::string::npos) << left.out;
  EXPECT_NE(left.out.find("what the false detections are:"), std::string::npos) << left.out;
  EXPECT_NE(left.out.find("left image alone: found 4 of 4 books"), std::string::npos) << left.out;
  // detect on such a pair says where its desk came from; without the stereo desk it is the
  // paper's error.
  const CliRun sim = run("simulate --seed 11 --no-marker --out " + tmp("nomarker"));
  ASSERT_EQ(sim.code, 0) << sim.err;
  const std::string pair = "detect --calib " + tmp("nomarker/calib.yml") + " --left " +
                           tmp("nomarker/left.png") + " --right " + tmp("nomarker/right.png");
  const CliRun d = run(pair + " --json " + tmp("nomarker/r.json"));
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_NE(d.out.find("desk plane measured in the stereo pair"), std::string::npos) << d.out;
  const auto j = nlohmann::json::parse(slurp(tmp("nomarker/r.json")));
  EXPECT_EQ(j["desk_source"], "stereo");
  EXPECT_EQ(j["books"].size(), 4u);
  expectCleanFailure(pair + " --no-stereo-desk", "marker");
  // The closed loop tunes its thresholds on that desk's ROI.
  const CliRun closed = run(pair + " --closed-loop");
  ASSERT_EQ(closed.code, 0) << closed.err;
  EXPECT_NE(closed.out.find("closed loop: T_H"), std::string::npos) << closed.out;
  EXPECT_NE(closed.out.find("desk plane measured in the stereo pair"), std::string::npos) << closed.out;
}

TEST_F(Cli, DemoWithoutTheCoverPlane) {
  // The same books, their depth from the corners alone: larger position errors.
  const auto [with, without] = demoWithAndWithout("--seed 1 --scenes 6", "--no-cover-plane");
  EXPECT_EQ(demoFigure(with.out, "found "), demoFigure(without.out, "found "));
  const double e_with = demoFigure(with.out, "mean position error ");
  const double e_without = demoFigure(without.out, "mean position error ");
  ASSERT_GT(e_with, 0) << with.out;
  EXPECT_LT(e_with, 0.6 * e_without) << with.out << without.out;
}

TEST_F(Cli, DemoWithTheLeftCamerasFrameAsTheWorld) {
  // Scenes 1-2 without the marker: the calibration re-expressed in the left camera's frame (no
  // vertical known; before, "no level plane" in every scene) finds the same books, moved back
  // into the robot base at the same places.
  const auto [robot, camera] = demoWithAndWithout("--seed 1 --scenes 2 --no-marker", "--camera-world");
  EXPECT_EQ(camera.out.find("failed"), std::string::npos) << camera.out;
  EXPECT_GT(demoFigure(camera.out, "found "), 0) << camera.out;
  EXPECT_EQ(demoFigure(camera.out, "found "), demoFigure(robot.out, "found "));
  EXPECT_NEAR(demoFigure(camera.out, "mean position error "),
              demoFigure(robot.out, "mean position error "), 0.05);
}

TEST_F(Cli, DemoWithoutTheSideFit) {
  // Scenes 1-8: the sides on their Hough lines, which are fitted to everything on them across
  // the ROI: the same books, a larger yaw error.
  const auto [with, without] = demoWithAndWithout("--seed 1 --scenes 8", "--no-side-fit");
  EXPECT_EQ(demoFigure(with.out, "found "), demoFigure(without.out, "found "));
  const double e_with = demoFigure(with.out, "mean psi error ");
  const double e_without = demoFigure(without.out, "mean psi error ");
  ASSERT_GT(e_with, 0) << with.out;
  EXPECT_LT(e_with, e_without) << with.out << without.out;
}

TEST_F(Cli, DemoWithoutTheLeftOnlyLift) {
  // Scene 97: a book whose only outline runs down its spine to the desk in the left view alone
  // is found by the lift from the left view (side_faces.h, liftLeftOutline), not without it.
  const auto [with, without] = demoWithAndWithout("--seed 97 --scenes 1", "--no-left-lift");
  EXPECT_EQ(demoFigure(with.out, "found "), demoFigure(without.out, "found ") + 1) << with.out << without.out;
  // And --no-level-repair is a flag detect and demo know.
  EXPECT_EQ(run("demo --seed 1 --scenes 1 --no-level-repair").code, 0);
}

TEST_F(Cli, DemoWithoutTheImplausibleRepair) {
  // Scene 75: a thin book's left and right outlines fit a rectangle in 3D but one end a few
  // pixels off in one view puts the top where no book can lie; the one-side repair finds it
  // (ChainOptions::repair_implausible_max_shift_px), --no-implausible-repair does not.
  const auto [with, without] = demoWithAndWithout("--seed 75 --scenes 1", "--no-implausible-repair");
  EXPECT_EQ(demoFigure(with.out, "found "), demoFigure(without.out, "found ") + 1) << with.out << without.out;
}

TEST_F(Cli, DemoWithoutTheHeightMap) {
  // Scene 100: a part of a cover is reported as a book unless the dense heights show the cover
  // running on beyond it.
  const auto [with, without] = demoWithAndWithout("--seed 100 --scenes 1", "--no-height-map");
  EXPECT_EQ(demoFigure(with.out, "%), "), 0) << with.out;  // "F of D detections false"
  EXPECT_EQ(demoFigure(without.out, "%), "), 1) << without.out;
  // detect says so, and the JSON has the outline it did not report.
  ASSERT_EQ(run("simulate --seed 100 --out " + tmp("s100")).code, 0);
  const std::string pair = "detect --calib " + tmp("s100/calib.yml") + " --left " +
                           tmp("s100/left.png") + " --right " + tmp("s100/right.png");
  const CliRun d = run(pair + " --json " + tmp("s100/r.json"));
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_NE(d.out.find("1 outline(s) not reported"), std::string::npos) << d.out;
  const auto j = nlohmann::json::parse(slurp(tmp("s100/r.json")));
  EXPECT_EQ(j["dropped_parts_left"].size(), 1u);
  EXPECT_EQ(j["books"].size(), 1u);
  const CliRun k = run(pair + " --no-height-map --json " + tmp("s100/k.json"));
  ASSERT_EQ(k.code, 0) << k.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(tmp("s100/k.json")))["books"].size(), 2u);
}

TEST_F(Cli, DemoWithOtherNoiseAndWithoutTheOcclusionSearch) {
  // Scene 58: a book under another one is found only by the search for books under books.
  const auto [with, without] = demoWithAndWithout("--seed 58 --scenes 1", "--no-occlusion-search");
  EXPECT_EQ(demoFigure(with.out, "found "), demoFigure(without.out, "found ") + 1)
      << with.out << without.out;
  // The same scene with other sensor noise is another render: other poses (times removed).
  const CliRun other = run("demo --seed 58 --scenes 1 --noise-seed 7");
  ASSERT_EQ(other.code, 0) << other.err;
  auto poses = [](const std::string& out) {
    return std::regex_replace(out, std::regex("[0-9.]+ ms"), "");
  };
  EXPECT_NE(poses(other.out), poses(with.out));
  EXPECT_EQ(poses(run("demo --seed 58 --scenes 1 --noise-seed 0").out), poses(with.out));
  expectCleanFailure("demo --scenes 1 --noise-seed -3", "noise-seed");
}

TEST_F(Cli, DetectStereoWritesTheDocumentedJson) {
  const CliRun r = run("detect " + stereoArgs() + " --json " + tmp("out.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("book(s)"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(tmp("out.json")));
  EXPECT_EQ(j["image_size"][0], 1024);
  EXPECT_EQ(j["image_size"][1], 768);
  EXPECT_TRUE(j["thresholds"].contains("canny_high"));
  EXPECT_TRUE(j["thresholds"].contains("hough"));
  const auto truth = nlohmann::json::parse(slurp(scene("truth.json")));
  ASSERT_GE(j["books"].size(), 1u);
  double best = 1e9;
  for (const auto& b : j["books"]) {
    EXPECT_EQ(b["corners_left"].size(), 4u);
    EXPECT_EQ(b["corners_right"].size(), 4u);
    EXPECT_EQ(b["corners_world"].size(), 4u);
    EXPECT_EQ(b["position"].size(), 3u);
    EXPECT_EQ(b["euler_deg"].size(), 3u);
    EXPECT_TRUE(b["under_another"].is_boolean());
    for (const auto& t : truth["books"]) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += std::pow(b["position"][k].get<double>() - t["centre"][k].get<double>(), 2);
      best = std::min(best, std::sqrt(d));
    }
  }
  // The world frame and units are the simulator's (metres, robot base): a book is reported
  // within 1 cm of a true centre. (Detection rates are the accuracy test's business.)
  EXPECT_LT(best, 0.01);
}

// A pair decoded from JPEG (quality 90): simulated scene 39's book 0 has a light strip along its
// border whose contrast is colour, which JPEG's half-resolution chroma blurs, and its outline
// takes the strip's inner edge 8 px inside. detect sharpens the chroma of JPEG files (by their
// content, whatever their names say), and the book is found; --no-jpeg-chroma, or the same
// images as PNG, keep the side off; --jpeg-chroma asks for it on any image.
TEST_F(Cli, JpegFilesGetTheirChromaSharpened) {
  ASSERT_EQ(run("simulate --seed 39 --out " + tmp("j39")).code, 0);
  const fs::path d = tmp("j39");
  for (const std::string v : {"left", "right"}) {
    const cv::Mat img = cv::imread((d / (v + ".png")).string());
    ASSERT_TRUE(cv::imwrite((d / (v + ".jpg")).string(), img, {cv::IMWRITE_JPEG_QUALITY, 90}));
    // The decoded JPEG written as PNG: the same pixels, not a JPEG file.
    ASSERT_TRUE(cv::imwrite((d / (v + "_decoded.png")).string(), cv::imread((d / (v + ".jpg")).string())));
  }
  const auto truth = nlohmann::json::parse(slurp((d / "truth.json").string()));
  // Whether a reported book's left corners lie within 3 px of the truth book 0's (any start).
  auto found = [&](const std::string& extra) {
    const CliRun r = run("detect --calib " + (d / "calib.yml").string() + " " + extra + " --json " + tmp("j39.json"));
    EXPECT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(slurp(tmp("j39.json")));
    const auto& t = truth["books"][0]["corners_left"];
    for (const auto& b : j["books"])
      for (int s = 0; s < 4; ++s) {
        double worst = 0;
        for (int k = 0; k < 4; ++k)
          worst = std::max(worst, std::hypot(b["corners_left"][k][0].get<double>() - t[(k + s) % 4][0].get<double>(),
                                             b["corners_left"][k][1].get<double>() - t[(k + s) % 4][1].get<double>()));
        if (worst < 3.0) return true;
      }
    return false;
  };
  const std::string jpeg = "--left " + (d / "left.jpg").string() + " --right " + (d / "right.jpg").string();
  const std::string decoded =
      "--left " + (d / "left_decoded.png").string() + " --right " + (d / "right_decoded.png").string();
  EXPECT_TRUE(found(jpeg));
  EXPECT_FALSE(found(jpeg + " --no-jpeg-chroma"));
  EXPECT_FALSE(found(decoded));
  EXPECT_TRUE(found(decoded + " --jpeg-chroma"));
}

TEST_F(Cli, ThresholdOptionsReachTheChain) {
  const CliRun r = run("detect " + stereoArgs() + " --canny-high 120 --hough-threshold 60 --json " + tmp("t.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(tmp("t.json")));
  EXPECT_DOUBLE_EQ(j["thresholds"]["canny_high"].get<double>(), 120.0);
  EXPECT_EQ(j["thresholds"]["hough"].get<int>(), 60);
}

TEST_F(Cli, DetectLeftOnlyIs2D) {
  const CliRun r = run("detect --left " + scene("left.png") + " --json " + tmp("2d.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(tmp("2d.json")));
  ASSERT_GE(j["books"].size(), 1u);
  EXPECT_EQ(j["books"][0]["corners_left"].size(), 4u);
  EXPECT_FALSE(j["books"][0].contains("corners_world"));

  // A photograph without the desk marker: the whole image is examined.
  const cv::Mat img = cv::imread(scene("left.png"));
  cv::imwrite(tmp("no_marker.png"), img(cv::Rect(300, 150, 724, 500)).clone());
  const CliRun p = run("detect --left " + tmp("no_marker.png") + " --json " + tmp("nm.json"));
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_NE(p.out.find("whole image"), std::string::npos) << p.out;
  const auto k = nlohmann::json::parse(slurp(tmp("nm.json")));
  EXPECT_EQ(k["roi"], nlohmann::json({0, 0, 724, 500}));
  EXPECT_GE(k["books"].size(), 1u);
  // Side faces looked for beyond every side (a view from above without the marker).
  const CliRun q = run("detect --left " + tmp("no_marker.png") + " --any-side-face --json " + tmp("any.json"));
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_GE(nlohmann::json::parse(slurp(tmp("any.json")))["books"].size(), 1u);
}

TEST_F(Cli, ExplicitRoi) {
  const CliRun r = run("detect " + stereoArgs() + " --roi 100,100,800,600 --json " + tmp("roi.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(tmp("roi.json")));
  EXPECT_EQ(j["roi"][0], 100);
  EXPECT_EQ(j["roi"][2], 800);
}

// Another sensor: the chain works at its working width and reports delivered pixels.
TEST_F(Cli, OtherImageSizeIsReportedInItsOwnPixels) {
  const CliRun s = run("simulate --seed 1 --image-size 640x480 --out " + tmp("vga"));
  ASSERT_EQ(s.code, 0) << s.err;
  ASSERT_EQ(cv::imread(tmp("vga/left.png")).size(), cv::Size(640, 480));
  const CliRun r = run("detect --calib " + tmp("vga/calib.yml") + " --left " + tmp("vga/left.png") +
                       " --right " + tmp("vga/right.png") + " --json " + tmp("vga.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(tmp("vga.json")));
  EXPECT_EQ(j["image_size"][0], 640);
  ASSERT_GE(j["books"].size(), 1u);
  for (const auto& b : j["books"])
    for (const auto& c : b["corners_left"]) {
      EXPECT_LT(c[0].get<double>(), 640.0);
      EXPECT_LT(c[1].get<double>(), 480.0);
    }
  expectCleanFailure("simulate --seed 1 --image-size 8x8 --out " + tmp("x"), "image-size");
  expectCleanFailure("simulate --seed 1 --image-size 640 --out " + tmp("x"), "WxH");
  expectCleanFailure("demo --scenes 1 --image-size 640x-480", "WxH");
  expectCleanFailure("demo --scenes 1 --jpeg-quality 0", "jpeg-quality");
  expectCleanFailure("demo --scenes 1 --tilt 10", "tilt");
  const CliRun plain = run("demo --scenes 1 --plain-desk");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_NE(plain.out.find("summary over 1 scene"), std::string::npos) << plain.out;
  expectCleanFailure("simulate --seed 1 --head-x 3 --out " + tmp("x"), "head-x");
  // The desk seen straight from above, the head over its middle: books are still found.
  const CliRun above = run("demo --scenes 2 --tilt -90 --head-x 0.7");
  ASSERT_EQ(above.code, 0) << above.err;
  int found_above = 0;
  const size_t at_found = above.out.find("found ");
  ASSERT_NE(at_found, std::string::npos) << above.out;
  ASSERT_EQ(std::sscanf(above.out.c_str() + at_found, "found %d", &found_above), 1);
  EXPECT_GE(found_above, 2) << above.out;
  expectCleanFailure("demo --scenes 1 --extra-blur -1", "extra-blur");
  // A real camera's artefacts on the simulator's images: the demo runs through them.
  const CliRun degraded = run("demo --scenes 1 --jpeg-quality 80 --extra-blur 0.5");
  ASSERT_EQ(degraded.code, 0) << degraded.err;
  EXPECT_NE(degraded.out.find("summary over 1 scene"), std::string::npos) << degraded.out;
  expectCleanFailure("detect " + stereoArgs() + " --working-width 5", "working width");
}

// Chessboard pairs rendered through a known rig (tests/support/chessboard.h): the written file
// is one detect --calib reads, with the rig's baseline.
TEST_F(Cli, CalibrateWritesACalibrationDetectReads) {
  const rovis::test::SyntheticStereoBoards rig;
  fs::create_directories(tmp("boards"));
  for (size_t i = 0; i < rig.views.size(); ++i) {
    cv::imwrite(tmp("boards/left" + std::to_string(i) + ".png"), rig.views[i].first);
    cv::imwrite(tmp("boards/right" + std::to_string(i) + ".png"), rig.views[i].second);
  }
  std::ofstream(tmp("boards/notes.txt")) << "not an image";
  const CliRun r = run("calibrate --dir " + tmp("boards") + " --square 0.03 --out " + tmp("boards.yml"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("8 of 8 pairs used"), std::string::npos) << r.out;
  double baseline = 0;
  const size_t at = r.out.find("baseline ");
  ASSERT_NE(at, std::string::npos) << r.out;
  ASSERT_EQ(std::sscanf(r.out.c_str() + at, "baseline %lf", &baseline), 1);
  EXPECT_NEAR(baseline, cv::norm(rig.t_rl), 0.002);
  cv::FileStorage f(tmp("boards.yml"), cv::FileStorage::READ);
  ASSERT_TRUE(f.isOpened());
  EXPECT_EQ(static_cast<int>(f["image_width"]), 640);
  cv::Mat K;
  f["K_L"] >> K;
  ASSERT_EQ(K.rows, 3);
  EXPECT_NEAR(K.at<double>(0, 0), 600, 6);
  // A board image as a "scene": detect accepts the calibration (no marker: explicit ROI).
  const CliRun d = run("detect --calib " + tmp("boards.yml") + " --left " + tmp("boards/left0.png") +
                       " --right " + tmp("boards/right0.png") + " --roi 10,10,600,450");
  EXPECT_EQ(d.code, 0) << d.err;
  // The same pairs in left/ and right/ folders (MATLAB's and many rigs' layout): the same rig.
  for (size_t i = 0; i < rig.views.size(); ++i) {
    fs::create_directories(tmp("folders/Left"));
    fs::create_directories(tmp("folders/Right"));
    fs::copy_file(tmp("boards/left" + std::to_string(i) + ".png"), tmp("folders/Left/" + std::to_string(i) + ".png"));
    fs::copy_file(tmp("boards/right" + std::to_string(i) + ".png"), tmp("folders/Right/" + std::to_string(i) + ".png"));
  }
  const CliRun folders = run("calibrate --dir " + tmp("folders") + " --square 0.03 --out " + tmp("folders.yml"));
  ASSERT_EQ(folders.code, 0) << folders.err;
  EXPECT_NE(folders.out.find("pairs from the folders left/ and right/"), std::string::npos) << folders.out;
  EXPECT_NE(folders.out.find("8 of 8 pairs used"), std::string::npos) << folders.out;
  EXPECT_NE(folders.out.find(r.out.substr(at, 20)), std::string::npos) << folders.out;
  // One pair whose right image shows the board elsewhere (cameras not triggered together).
  fs::copy(tmp("folders"), tmp("moved"), fs::copy_options::recursive);
  fs::copy_file(tmp("folders/Right/6.png"), tmp("moved/Right/3.png"), fs::copy_options::overwrite_existing);
  const CliRun moved = run("calibrate --dir " + tmp("moved") + " --square 0.03 --out " + tmp("moved.yml"));
  ASSERT_EQ(moved.code, 0) << moved.err;
  EXPECT_NE(moved.out.find("pair 3.png: stereo reprojection RMS"), std::string::npos) << moved.out;
  EXPECT_NE(moved.out.find("7 of 8 pairs used"), std::string::npos) << moved.out;
  double moved_baseline = 0;
  const size_t at_moved = moved.out.find("baseline ");
  ASSERT_NE(at_moved, std::string::npos) << moved.out;
  ASSERT_EQ(std::sscanf(moved.out.c_str() + at_moved, "baseline %lf", &moved_baseline), 1);
  EXPECT_NEAR(moved_baseline, cv::norm(rig.t_rl), 0.002);
  const CliRun all = run("calibrate --dir " + tmp("moved") + " --square 0.03 --keep-all-pairs --out " + tmp("moved.yml"));
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_NE(all.out.find("8 of 8 pairs used"), std::string::npos) << all.out;
  const CliRun rational = run("calibrate --dir " + tmp("folders") + " --square 0.03 --rational --out " + tmp("r.yml"));
  ASSERT_EQ(rational.code, 0) << rational.err;
  cv::FileStorage fr(tmp("r.yml"), cv::FileStorage::READ);
  cv::Mat D8;
  fr["D_R"] >> D8;
  EXPECT_EQ(D8.total(), 8u);

  // Bad input, and the existing file is kept.
  const std::string before = slurp(tmp("boards.yml"));
  expectCleanFailure("calibrate --dir " + tmp("no-such-dir") + " --out " + tmp("boards.yml"), "not found");
  expectCleanFailure("calibrate --dir " + tmp("boards") + " --board 6x6 --out " + tmp("boards.yml"), "ambiguous");
  expectCleanFailure("calibrate --dir " + tmp("boards") + " --board 9 --out " + tmp("boards.yml"), "WxH");
  expectCleanFailure("calibrate --dir " + tmp("boards") + " --board 7x5 --square 0.03 --out " + tmp("boards.yml"),
                     "found in both images of only 0 of 8");
  expectCleanFailure("calibrate --dir " + tmp("boards") + " --left-prefix l --right-prefix l --out " + tmp("boards.yml"),
                     "prefix");
  expectCleanFailure("calibrate --dir " + tmp("boards") + " --world-from-left " + tmp("none.yml") + " --out " +
                         tmp("boards.yml"),
                     "none.yml");
  expectCleanFailure("calibrate --dir " + tmp("boards") + " --square 0.03 --out /nonexistent-dir/c.yml", "c.yml");
  fs::create_directories(tmp("empty"));
  expectCleanFailure("calibrate --dir " + tmp("empty") + " --out " + tmp("boards.yml"), "no image pairs");
  EXPECT_EQ(slurp(tmp("boards.yml")), before);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().rfind(".partial-", 0), std::string::npos) << e.path();
}

TEST_F(Cli, BadInputFailsWithOneClearLine) {
  expectCleanFailure("detect --calib " + scene("calib.yml") + " --left " + tmp("missing.png") +
                         " --right " + scene("right.png"),
                     "not found");
  std::ofstream(tmp("garbage.png")) << "this is not a png";
  expectCleanFailure("detect --left " + tmp("garbage.png"), "cannot be decoded");
  cv::Mat small;
  cv::resize(cv::imread(scene("right.png")), small, {640, 480});
  cv::imwrite(tmp("small.png"), small);
  expectCleanFailure("detect --calib " + scene("calib.yml") + " --left " + scene("left.png") +
                         " --right " + tmp("small.png"),
                     "differ in size");
  std::ofstream(tmp("bad_calib.yml")) << "%YAML:1.0\n---\nimage_width: 1024\n";
  expectCleanFailure("detect --calib " + tmp("bad_calib.yml") + " --left " + scene("left.png") +
                         " --right " + scene("right.png"),
                     "P_L");
  std::ofstream(tmp("sing.yml"))
      << "%YAML:1.0\n---\nimage_width: 1024\nimage_height: 768\n"
         "P_L: !!opencv-matrix\n   rows: 3\n   cols: 4\n   dt: d\n   data: [1,2,3,0,2,4,6,0,0,0,0,1]\n"
         "P_R: !!opencv-matrix\n   rows: 3\n   cols: 4\n   dt: d\n   data: [800,0,512,-96,0,800,384,0,0,0,1,0]\n";
  expectCleanFailure("detect --calib " + tmp("sing.yml") + " --left " + scene("left.png") +
                         " --right " + scene("right.png"),
                     "singular");
  expectCleanFailure("detect " + stereoArgs() + " --roi 900,700,300,300", "outside");
  expectCleanFailure("detect " + stereoArgs() + " --roi 1,2,3", "X,Y,W,H");
  expectCleanFailure("detect " + stereoArgs() + " --canny-high 999", "canny-high");
  expectCleanFailure("detect " + stereoArgs() + " --bogus 1", "unknown option");
  expectCleanFailure("detect --left " + scene("left.png") + " --right " + scene("right.png"), "--calib");
  expectCleanFailure("simulate --seed 1 --lux -5 --out " + tmp("x"), "--lux");
  expectCleanFailure("detect " + stereoArgs() + " --json /nonexistent-dir/out.json", "cannot write");
  expectCleanFailure("detect " + stereoArgs() + " --classifier " + tmp("missing.yml"), "not found");
}

std::vector<std::string> csvLines(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  return lines;
}

// Columns of a CSV line, quotes respected (titles and error messages may be quoted).
size_t csvColumns(const std::string& line) {
  size_t n = 1;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) ++n;
  }
  return n;
}

TEST_F(Cli, EvaluateWritesTheReport) {
  const std::string out = tmp("eval");
  const CliRun r = run("evaluate --pairs 3 --seed 5 --methods open --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 3) << "one progress line per pair: " << r.err;
  EXPECT_NE(r.err.find("pair 3/3"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("report: " + out + "/report.md"), std::string::npos) << r.out;
  for (const char* f : {"report.md", "books.csv", "pairs.csv", "position_error.png", "psi_error.png",
                        "detection_rate.png"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const std::string md = slurp(fs::path(out) / "report.md");
  EXPECT_NE(md.find("rovis-cli evaluate --pairs 3 --seed 5 --methods open --out"), std::string::npos);
  EXPECT_NE(md.find("| open | Max error"), std::string::npos) << md;
  EXPECT_NE(md.find("paper, open loop"), std::string::npos);
  const auto pairs = csvLines(fs::path(out) / "pairs.csv");
  ASSERT_EQ(pairs.size(), 4u);
  for (const auto& l : pairs) EXPECT_EQ(csvColumns(l), csvColumns(pairs[0])) << l;
  const auto books = csvLines(fs::path(out) / "books.csv");
  ASSERT_GE(books.size(), 4u);  // at least one book per pair
  for (const auto& l : books) EXPECT_EQ(csvColumns(l), csvColumns(books[0])) << l;
  EXPECT_EQ(csvColumns(books[0]), 24u);  // ... the last one says where a missed book was lost
  EXPECT_EQ(csvColumns(pairs[0]), 18u);
}

TEST_F(Cli, EvaluateHelpListsTheOptions) {
  const CliRun r = run("evaluate --help");
  EXPECT_EQ(r.code, 0);
  for (const char* o : {"--pairs", "--seed", "--out", "--methods", "--min-lux", "--max-lux", "--n-max", "median", "otsu"})
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
  EXPECT_NE(run("--help").out.find("evaluate"), std::string::npos);
}

TEST_F(Cli, EvaluateBadArgumentsFailWithOneLine) {
  const std::string out = " --out " + tmp("eval_bad");
  expectCleanFailure("evaluate --pairs 0" + out, "--pairs");
  expectCleanFailure("evaluate --pairs x" + out, "--pairs");
  expectCleanFailure("evaluate --min-lux 2000 --max-lux 10" + out, "--min-lux");
  expectCleanFailure("evaluate --min-lux 0.5" + out, "--min-lux");
  expectCleanFailure("evaluate --methods open,sobel" + out, "unknown method 'sobel'");
  expectCleanFailure("evaluate --methods open,open" + out, "twice");
  expectCleanFailure("evaluate --methods open," + out, "--methods");
  expectCleanFailure("evaluate --seed -1" + out, "--seed");
  expectCleanFailure("evaluate --n-max 0" + out, "--n-max");
  expectCleanFailure("evaluate --bogus 3" + out, "unknown option");
  std::ofstream(tmp("a_file")) << "x";
  expectCleanFailure("evaluate --pairs 1 --out " + tmp("a_file") + "/sub", "output folder");
  // A failed run leaves an existing report alone.
  fs::create_directories(tmp("eval_keep"));
  std::ofstream(tmp("eval_keep/report.md")) << "keep\n";
  EXPECT_NE(run("evaluate --pairs 0 --out " + tmp("eval_keep")).code, 0);
  EXPECT_EQ(slurp(tmp("eval_keep/report.md")), "keep\n");
}

TEST_F(Cli, SurfaceWritesCsvAndHeatMap) {
  const CliRun r = run("surface --calib " + scene("calib.yml") + " --left " + scene("left.png") +
                       " --step 8 --csv " + tmp("s.csv") + " --png " + tmp("s.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("grid maximum y"), std::string::npos) << r.out;
  std::ifstream f(tmp("s.csv"));
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "canny_high,hough_threshold,y,lines");
  int rows = 0;
  double ymax = 0;
  while (std::getline(f, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 3) << line;
    std::stringstream ss(line);
    std::string th, thg, y;
    std::getline(ss, th, ',');
    std::getline(ss, thg, ',');
    std::getline(ss, y, ',');
    ymax = std::max(ymax, std::stod(y));
  }
  EXPECT_EQ(rows, 32 * 13);  // T_H 0, 8, ..., 248 and T_HG 0, 8, ..., 96
  EXPECT_GT(ymax, 0.0);
  const cv::Mat png = cv::imread(tmp("s.png"));
  EXPECT_FALSE(png.empty());
}

TEST_F(Cli, DetectClosedLoopReportsItsThresholds) {
  const CliRun r = run("detect " + stereoArgs() + " --closed-loop --json " + tmp("cl.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("closed loop: T_H"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("evaluations"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(tmp("cl.json")));
  // The JSON reports the thresholds the controller chose, not the defaults.
  const std::string line = r.out.substr(r.out.find("closed loop: T_H"));
  int th = -1, thg = -1;
  ASSERT_EQ(std::sscanf(line.c_str(), "closed loop: T_H %d, T_HG %d", &th, &thg), 2) << line;
  EXPECT_EQ(j["thresholds"]["canny_high"].get<double>(), th);
  EXPECT_EQ(j["thresholds"]["hough"].get<int>(), thg);
}

TEST_F(Cli, SurfaceAndClosedLoopBadArgumentsFailWithOneLine) {
  expectCleanFailure("surface --left " + scene("left.png"), "--csv");
  expectCleanFailure("surface --left " + tmp("missing.png") + " --csv " + tmp("x.csv"), "missing.png");
  expectCleanFailure("surface --left " + scene("left.png") + " --step 0 --csv " + tmp("x.csv"), "step");
  expectCleanFailure("surface --left " + scene("left.png") + " --n-max 0 --csv " + tmp("x.csv"), "n-max");
  expectCleanFailure("surface --left " + scene("left.png") + " --csv /nonexistent/dir/s.csv", "s.csv");
  expectCleanFailure("surface --left " + scene("left.png") + " --roi 5000,0,10,10 --csv " + tmp("x.csv"), "ROI");
  expectCleanFailure("detect " + stereoArgs() + " --n-max 50", "--closed-loop");
  expectCleanFailure("detect " + stereoArgs() + " --closed-loop --n-max x", "n-max");
}

TEST_F(Cli, MarkerOutOfViewIsAClearError) {
  // Tilt the head up to the wall: the marker is not in view and no ROI is given.
  const CliRun s = run("simulate --seed 4 --tilt 15 --out " + tmp("away"));
  ASSERT_EQ(s.code, 0) << s.err;
  expectCleanFailure("detect --calib " + tmp("away/calib.yml") + " --left " + tmp("away/left.png") +
                         " --right " + tmp("away/right.png"),
                     "marker");
}

TEST_F(Cli, ExistingJsonIsNotLostOnFailure) {
  std::ofstream(tmp("keep.json")) << "{\"keep\": true}\n";
  const CliRun r = run("detect --calib " + tmp("bad_calib_missing.yml") + " --left " + scene("left.png") +
                    " --right " + scene("right.png") + " --json " + tmp("keep.json"));
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(slurp(tmp("keep.json")), "{\"keep\": true}\n");
}

}  // namespace

namespace {

// Frames of `img` into an MJPEG AVI, what a camera would deliver.
void writeVideo(const std::string& path, const cv::Mat& img, int frames) {
  ASSERT_TRUE(rovis::test::writeMjpeg(path, img, frames)) << path;
}

}  // namespace

TEST_F(Cli, CaptureRecordsPairsThatDetectAndReplayRead) {
  writeVideo(tmp("cap_l.avi"), cv::imread(scene("left.png")), 3);
  writeVideo(tmp("cap_r.avi"), cv::imread(scene("right.png")), 3);
  const std::string out = tmp("captured");
  const std::string cam = "capture --camera " + tmp("cap_l.avi") + " --camera-right " + tmp("cap_r.avi");
  CliRun r = run(cam + " --calib " + scene("calib.yml") + " --count 2 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("1024x768"), std::string::npos) << r.out;
  for (const char* f : {"left0001.png", "right0001.png", "left0002.png", "right0002.png", "calib.yml"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  EXPECT_FALSE(fs::exists(fs::path(out) / "left0003.png"));
  // The recorded pair is a pair detect finds the books in.
  r = run("detect --calib " + out + "/calib.yml --left " + out + "/left0002.png --right " + out + "/right0002.png");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("book(s)"), std::string::npos);
  EXPECT_EQ(r.out.find("0 book(s)"), std::string::npos) << r.out;
  // More pairs into the same folder go on after the last; nothing is replaced.
  const auto before = fs::last_write_time(fs::path(out) / "left0001.png");
  r = run(cam + " --calib " + scene("calib.yml") + " --count 1 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(fs::path(out) / "left0003.png"));
  EXPECT_EQ(fs::last_write_time(fs::path(out) / "left0001.png"), before);
  // A side-by-side source, without a calibration (chessboard pairs for calibrate).
  cv::Mat both;
  cv::hconcat(cv::imread(scene("left.png")), cv::imread(scene("right.png")), both);
  writeVideo(tmp("cap_sbs.avi"), both, 1);
  r = run("capture --camera " + tmp("cap_sbs.avi") + " --out " + tmp("captured_sbs"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(cv::imread(tmp("captured_sbs") + "/right0001.png").size(), cv::Size(1024, 768));
  EXPECT_FALSE(fs::exists(tmp("captured_sbs") + "/calib.yml"));
}

TEST_F(Cli, CaptureFaultsFailWithOneLineAndKeepThePairs) {
  writeVideo(tmp("short_l.avi"), cv::imread(scene("left.png")), 2);
  writeVideo(tmp("short_r.avi"), cv::imread(scene("right.png")), 2);
  const std::string cam = "capture --camera " + tmp("short_l.avi") + " --camera-right " + tmp("short_r.avi");
  // The source ends after two pairs: the fault is named, the two pairs stay.
  const CliRun r = run(cam + " --count 5 --out " + tmp("short"));
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("delivered no frame"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(tmp("short") + "/right0002.png"));
  expectCleanFailure("capture --camera " + tmp("no_such.avi") + " --out " + tmp("c1"), "cannot open");
  cv::Mat small;
  cv::resize(cv::imread(scene("left.png")), small, {640, 480});
  writeVideo(tmp("small.avi"), small, 1);
  expectCleanFailure("capture --camera " + tmp("small.avi") + " --camera-right " + tmp("small.avi") +
                         " --calib " + scene("calib.yml") + " --out " + tmp("c2"),
                     "calibration is for 1024x768");
  expectCleanFailure("capture --camera " + tmp("small.avi") + " --out " + tmp("c3") + " --count 0", "--count");
  expectCleanFailure("capture --camera " + tmp("small.avi") + " --out " + tmp("c4") + " --fourcc MJ", "FOURCC");
  expectCleanFailure("capture --out " + tmp("c5"), "--camera");
}
