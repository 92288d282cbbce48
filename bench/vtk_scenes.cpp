// rovis_vtk_scenes: the chain on the simulator's scenes drawn by another renderer (VTK,
// tests/support/vtk_desk), scored against the ground truth like `rovis-cli demo`. Not a test and
// not a benchmark: the measurement behind README's "scenes rendered by VTK" figures.
//
//   tests/ui/run_under_x.sh build/bench/rovis_vtk_scenes --scenes 100 [--seed 1] [--lux 500]
//       [--daylight F] [--no-shadows] [--no-bayer] [--jpeg-quality Q] [--no-jpeg-chroma] [--out DIR] [--diagnose]
//       [--method open|closed|median|otsu]   (the evaluation's threshold methods; default open)
//       [--left-only]   the 2D recognition of the left image alone, as `detect --left` runs it
//       [--correlate-marker] [--marker-corners]   the desk plane from the marker as `demo` takes them
//       [--no-left-lift]                          no "top + side face" lift from the left view alone
//       [--no-implausible-repair]                 no one-side repair of matches that cannot lie on the desk
//
// --out DIR writes every scene as DIR/scene_N/{left.png,right.png,calib.yml,desk.yml,truth.json},
// the layout `rovis-cli simulate` writes, so `rovis-cli detect` can be run on them.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "eval/closed_loop_method.h"
#include "eval/evaluation.h"
#include "eval/scene_evaluation.h"
#include "vtk_desk/vtk_desk_renderer.h"

using namespace rovis;

namespace {

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "rovis_vtk_scenes: %s\nusage: rovis_vtk_scenes [--seed N] [--scenes K] [--lux L] "
               "[--daylight F] [--no-shadows] [--no-bayer] [--jpeg-quality Q] [--no-jpeg-chroma] [--out DIR] "
               "[--diagnose] [--method open|closed|median|otsu]\n  [--canny-high T_H] [--hough-threshold T_HG] [--left-only]\n  [--chain-blur SIGMA] [--correlate-marker] [--marker-corners] [--no-left-lift] [--no-implausible-repair]\n",
               why.c_str());
  std::exit(2);
}

double number(const std::string& flag, const char* text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v >= lo && v <= hi))
    usage(flag + " takes a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  int first = 1, n = 10;
  std::string out;
  bool diagnose = false, left_only = false, no_jpeg_chroma = false;
  std::string method_name = "open";
  pipeline::ChainOptions options;
  testing::VtkRenderOptions ro;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage(f + " needs a value");
      return argv[++i];
    };
    if (f == "--seed") first = static_cast<int>(number(f, value(), 0, 2e9));
    else if (f == "--scenes") n = static_cast<int>(number(f, value(), 1, 10000));
    else if (f == "--lux") ro.lux = number(f, value(), 1, 5000);
    else if (f == "--daylight") ro.daylight_fraction = number(f, value(), 0, 1);
    else if (f == "--jpeg-quality") ro.jpeg_quality = static_cast<int>(number(f, value(), 1, 100));
    else if (f == "--no-jpeg-chroma") no_jpeg_chroma = true;
    else if (f == "--no-shadows") ro.shadows = false;
    else if (f == "--no-bayer") ro.bayer = false;
    else if (f == "--out") out = value();
    else if (f == "--diagnose") diagnose = true;
    else if (f == "--left-only") left_only = true;
    else if (f == "--correlate-marker") options.correlate_marker_plane = true;
    else if (f == "--marker-corners") options.correlate_marker_clipped = 2;
    else if (f == "--no-left-lift") options.lift_left_only = false;
    else if (f == "--no-implausible-repair") options.repair_implausible_max_shift_px = 0;
    else if (f == "--method") method_name = value();
    else if (f == "--canny-high") options.boundary.canny_high = number(f, value(), 1, 255);
    else if (f == "--chain-blur") options.boundary.blur_sigma_px = number(f, value(), 0.3, 5);
    else if (f == "--hough-threshold") options.boundary.hough_threshold = static_cast<int>(number(f, value(), 1, 1000));
    else usage("unknown option " + f);
  }
  // Images decoded from JPEG get their chroma sharpened, as rovis-cli does for JPEG files.
  options.boundary.jpeg_chroma = ro.jpeg_quality > 0 && !no_jpeg_chroma;
  try {
    testing::VtkDeskRenderer renderer;
    const sim::RigOptions rig;
    const camera::StereoCalibration calib = sim::rigCalibration(rig);
    eval::Method method;
    if (method_name == "open") method = eval::openLoopMethod(options);
    else if (method_name == "closed") method = eval::closedLoopMethod(options);
    else if (method_name == "median") method = eval::medianMethod(options);
    else if (method_name == "otsu") method = eval::otsuMethod(options);
    else usage("--method takes open, closed, median or otsu");
    if (left_only && method_name != "open") usage("--left-only runs the open loop only");
    const eval::MatchOptions match;
    int required = 0, found = 0, detections = 0, falses = 0, matched = 0, failed = 0;
    double sum_pos = 0, sum_psi = 0, max_pos = 0;
    std::map<std::string, int> losses, false_kinds;
    // One scene's score into the totals, and with --diagnose where its books went.
    auto tally = [&](const eval::SceneScore& sc, const std::vector<eval::BookDiagnosis>& lost,
                     const std::vector<eval::FalseDiagnosis>& wrong) {
      required += sc.required;
      found += sc.found;
      detections += sc.detections;
      falses += sc.false_detections;
      if (!diagnose) return;
      for (const auto& d : lost) {
        if (d.loss == eval::Loss::kFound) continue;
        std::printf("  book %d not found: %s\n", d.truth_id, eval::lossName(d.loss));
        ++losses[eval::lossName(d.loss)];
      }
      for (const auto& f : wrong) {
        std::printf("  false detection %d: %s\n", f.detection, eval::falseKindName(f.kind));
        ++false_kinds[eval::falseKindName(f.kind)];
      }
    };
    for (int s = first; s < first + n; ++s) {
      const sim::Scene scene = sim::generateScene(static_cast<uint64_t>(s));
      const testing::VtkStereoRender r = renderer.render(scene, rig, ro, static_cast<uint64_t>(s));
      if (!out.empty()) {
        const std::string dir = out + "/scene_" + std::to_string(s);
        std::filesystem::create_directories(dir);
        if (!cv::imwrite(dir + "/left.png", r.left) || !cv::imwrite(dir + "/right.png", r.right))
          throw Error(ErrorCode::kFileNotFound, "cannot write the images into " + dir);
        camera::saveCalibration(calib, dir + "/calib.yml");
        roi::saveDeskGeometry(sim::deskGeometry(scene.desk), dir + "/desk.yml");
        sim::writeTruthJson(r.truth, dir + "/truth.json");
      }
      if (left_only) {
        // As `detect --left`: the marker if it is in view, else the whole image.
        pipeline::ChainOptions o2 = options;
        o2.whole_image_without_marker = true;
        const pipeline::ViewResult v = pipeline::recognizeView(r.left, std::nullopt, o2);
        const eval::SceneScore sc = eval::scoreView(r.truth, v.books, match);
        std::printf("scene %d: %zu books, %d to find, %d found, %d detected, %d false (left image)\n", s,
                    r.truth.books.size(), sc.required, sc.found, sc.detections, sc.false_detections);
        tally(sc, diagnose ? eval::diagnoseView(r.truth, v, match) : std::vector<eval::BookDiagnosis>{},
              diagnose ? eval::diagnoseFalseDetections(r.truth, eval::withoutPose(v.books), match)
                       : std::vector<eval::FalseDiagnosis>{});
        continue;
      }
      pipeline::StereoResult res;
      try {
        eval::MethodInfo info;
        res = method.run(r.left, r.right, calib, &info);
      } catch (const Error& e) {
        const eval::SceneScore sc = eval::scoreScene(r.truth, {}, match);
        std::printf("scene %d: %zu books, the chain failed: %s\n", s, r.truth.books.size(), e.what());
        tally(sc, {}, {});
        ++failed;
        if (diagnose) losses["chain failed"] += sc.required;
        continue;
      }
      const eval::SceneScore sc = eval::scoreScene(r.truth, res.books, match);
      std::printf("scene %d: %zu books, %d to find, %d found, %d detected, %d false\n", s,
                  r.truth.books.size(), sc.required, sc.found, sc.detections, sc.false_detections);
      for (const auto& e : sc.errors) {
        if (diagnose && e.position_error_m > 0.005)
          std::printf("  book %d: position error %.1f mm, psi error %.2f deg\n", e.truth_id,
                      1000 * e.position_error_m, e.psi_error_deg);
        sum_pos += e.position_error_m;
        sum_psi += e.psi_error_deg;
        max_pos = std::max(max_pos, e.position_error_m);
        ++matched;
      }
      tally(sc, diagnose ? eval::diagnoseScene(r.truth, res, match) : std::vector<eval::BookDiagnosis>{},
            diagnose ? eval::diagnoseFalseDetections(r.truth, res.books, match)
                     : std::vector<eval::FalseDiagnosis>{});
    }
    const std::string what = std::string(left_only ? "left image alone (2D), " : "") + method_name +
                             " loop, VTK-rendered scenes " + std::to_string(first) + "-" +
                             std::to_string(first + n - 1);
    std::printf("\n%s at %.0f lx (daylight %.2f, shadows %s, %s%s): found %d of %d books (%.1f %%), "
                "%d of %d detections false",
                what.c_str(), ro.lux, ro.daylight_fraction, ro.shadows ? "on" : "off",
                ro.bayer ? "Bayer" : "RGB",
                ro.jpeg_quality ? (", JPEG " + std::to_string(ro.jpeg_quality)).c_str() : "", found,
                required, required ? 100.0 * found / required : 100.0, falses, detections);
    if (!left_only)
      std::printf(", mean position error %.2f mm (max %.2f), mean psi error %.2f deg",
                  matched ? 1000 * sum_pos / matched : 0.0, 1000 * max_pos,
                  matched ? sum_psi / matched : 0.0);
    std::printf("\n");
    if (failed) std::printf("the chain failed on %d of the %d scenes\n", failed, n);
    if (diagnose) {
      for (const auto& [k, v] : losses) std::printf("  lost: %-28s %d\n", k.c_str(), v);
      for (const auto& [k, v] : false_kinds) std::printf("  false: %-44s %d\n", k.c_str(), v);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rovis_vtk_scenes: %s\n", e.what());
    return 1;
  }
  return 0;
}
