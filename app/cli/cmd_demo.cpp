#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli/chain_args.h"
#include "cli/commands.h"
#include "common/error.h"
#include "eval/scene_evaluation.h"
#include "sim/desk_scene.h"

namespace rovis::cli {

namespace {
std::string helpText() {
  return "usage: rovis-cli demo [--seed N] [--scenes K] [--lux L] [--daylight F] [options]\n"
         "Simulates K desk scenes, recognises the books in each stereo pair and prints their\n"
         "poses next to the simulator's ground truth, then a summary.\n"
         "  --seed N       first scene seed (default 1)\n"
         "  --scenes K     number of scenes, [1, 10000] (default 3)\n"
         "  --lux L        illuminance (default 500)\n"
         "  --daylight F   share of daylight, [0, 1] (default 0)\n"
         "  --noise-seed N    the sensor noise of scene S drawn with seed N + S (default: S):\n"
         "                 the same scenes with other noise, for the spread of the figures\n"
         "  --jpeg-quality Q  pass both images through JPEG at quality Q, [1, 100] (default: no)\n"
         "  --extra-blur S    blur both images with a Gaussian of S px first, [0, 10] (default 0)\n"
         "  --focal-px F   the lenses' focal length in pixels after --image-size (default 820\n"
         "                 at 1024x768): another field of view, books larger or smaller\n"
         "  --tilt DEG     the head's tilt, [-90, 0] (default -50; -90 looks straight down)\n"
         "  --head-x X     the head's distance ahead of the robot base in m (default 0; over\n"
         "                 the desk's middle at 0.7)\n"
         "  --baseline B   the distance of the two cameras in m (default 0.12)\n"
         "  --plain-desk   a plain grey desk top without grain (the stereo stage cannot measure it)\n"
         "  --image-size WxH  the rig's sensor in pixels, same field of view (default 1024x768;\n"
         "                 a book counts as found within 8 px per 1024 px of width)\n"
         "  --no-marker    desks without the marker (the chain measures the desk in stereo)\n"
         "  --camera-world the chain gets the rig's calibration with the left camera's frame as\n"
         "                 the world (as calibrate writes it without --world-from-left); its\n"
         "                 results are moved back into the robot base to be scored\n"
         "  --diagnose     say for every book that was not found at which stage it was lost,\n"
         "                 and what every false detection is\n" +
         chainUsage();
}
}  // namespace

int runDemo(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "--help") {
    std::cout << helpText();
    return 0;
  }
  std::set<std::string> keys = chainKeys();
  keys.insert({"seed", "scenes", "lux", "daylight", "image-size", "focal-px", "jpeg-quality", "extra-blur",
               "noise-seed", "tilt", "head-x", "baseline"});
  const Args a(argv, keys, chainFlags({"diagnose", "no-marker", "left-only", "plain-desk", "camera-world"}));
  std::map<std::string, int> losses, false_kinds;
  auto diagnose = [&](const std::vector<eval::BookDiagnosis>& books,
                      const std::vector<eval::FalseDiagnosis>& falses) {
    for (const auto& d : books) {
      ++losses[eval::lossName(d.loss)];
      if (d.loss != eval::Loss::kFound)
        std::printf("  book %d not found: %s\n", d.truth_id, eval::lossName(d.loss));
    }
    for (const auto& f : falses) {
      ++false_kinds[eval::falseKindName(f.kind)];
      std::printf("  detection %d is no book: %s", f.detection, eval::falseKindName(f.kind));
      if (f.truth_id >= 0)
        std::printf(" (book %d: %.0f %% of it on the book, covering %.0f %% of the book)",
                    f.truth_id, 100 * f.on_book, 100 * f.of_book);
      std::printf("\n");
    }
  };
  const pipeline::ChainOptions o = chainOptions(a);
  const int first = a.integer("seed", 1, 0, 2000000000);
  const int n = a.integer("scenes", 3, 1, 10000);
  const int noise_offset = a.integer("noise-seed", 0, 0, 1000000000);
  sim::Illumination light;
  light.lux = a.number("lux", 500, 1, 100000);
  light.daylight_fraction = a.number("daylight", 0, 0, 1);
  sim::RigOptions rig = sim::RigOptions().withImageSize(
      a.size("image-size", sim::RigOptions().image_size, 16, 8192));
  // Another lens on the same sensor: the books look larger or smaller.
  rig.focal_px = a.number("focal-px", rig.focal_px, 100, 20000);
  // Another view of the desk: steeper, up to straight from above (with the head over the desk).
  rig.tilt_deg = a.number("tilt", rig.tilt_deg, -90, 0);
  rig.head_position[0] = a.number("head-x", rig.head_position[0], -2, 2);
  rig.baseline_m = a.number("baseline", rig.baseline_m, 0.01, 2);
  rig.check();
  const camera::StereoCalibration calib = sim::rigCalibration(rig);
  // What the chain is given: the rig's calibration, or the same in the left camera's frame.
  cv::Matx44d world_from_left = cv::Matx44d::eye();
  const bool camera_world = a.has("camera-world");
  const camera::StereoCalibration chain_calib =
      camera_world ? calib.inLeftCameraFrame(&world_from_left) : calib;
  const int jpeg = a.integer("jpeg-quality", 0, 1, 100);
  const double blur = a.number("extra-blur", 0, 0, 10);
  // What a real camera's pipeline adds to the simulator's images: more blur, JPEG coding
  // (block artefacts, chroma at half resolution).
  auto degrade = [&](cv::Mat* img) {
    if (blur > 0) cv::GaussianBlur(*img, *img, {0, 0}, blur);
    if (a.has("jpeg-quality")) {
      std::vector<uchar> buf;
      cv::imencode(".jpg", *img, buf, {cv::IMWRITE_JPEG_QUALITY, jpeg});
      *img = cv::imdecode(buf, cv::IMREAD_COLOR);
    }
  };
  eval::MatchOptions match;
  match.max_corner_px *= rig.image_size.width / 1024.0;

  int required = 0, found = 0, detections = 0, falses = 0, matched = 0, failed = 0;
  double sum_pos = 0, sum_psi = 0, sum_ms = 0;
  // The desk plane against the simulated desk: from the marker ([0]) and measured in stereo
  // (no marker in both views, [1]).
  struct DeskStats {
    int scenes = 0;
    double sum_tilt = 0, max_tilt = 0, sum_dz = 0, max_dz = 0;
  };
  std::array<DeskStats, 2> desk_stats{};
  for (int s = first; s < first + n; ++s) {
    sim::Scene scene = sim::generateScene(static_cast<uint64_t>(s));
    scene.desk.draw_marker = !a.has("no-marker");
    scene.desk.plain_top = a.has("plain-desk");
    sim::StereoRender r = sim::renderStereo(
        scene, rig, light, {}, static_cast<uint64_t>(s) + static_cast<uint64_t>(noise_offset));
    degrade(&r.left);
    degrade(&r.right);
    // Decoded from JPEG with --jpeg-quality: as detect does for JPEG files.
    pipeline::ChainOptions os = o;
    autoJpegChroma(a, r.left, a.has("jpeg-quality"), &os);
    if (a.has("left-only")) {
      pipeline::ChainOptions o2 = os;
      o2.whole_image_without_marker = true;  // as detect --left
      const auto t0 = std::chrono::steady_clock::now();
      pipeline::ViewResult v;
      try {
        v = pipeline::recognizeView(r.left, std::nullopt, o2);
      } catch (const Error& e) {
        std::printf("scene %d (%.0f lx): the 2D recognition failed: %s\n", s, light.lux, e.what());
        ++failed;
        required += eval::scoreView(r.truth, {}, match).required;
        continue;
      }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      sum_ms += ms;
      const eval::SceneScore sc = eval::scoreView(r.truth, v.books, match);
      std::printf("scene %d (%.0f lx): %zu books on the desk, %d detected in the left image, %d "
                  "false, %.1f ms\n",
                  s, light.lux, r.truth.books.size(), sc.detections, sc.false_detections, ms);
      required += sc.required;
      found += sc.found;
      detections += sc.detections;
      falses += sc.false_detections;
      if (a.has("diagnose"))
        diagnose(eval::diagnoseView(r.truth, v, match, 3.0 * rig.image_size.width / 1024.0),
                 eval::diagnoseFalseDetections(r.truth, eval::withoutPose(v.books), match));
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    pipeline::StereoResult res;
    try {
      res = pipeline::recognizeStereo(r.left, r.right, chain_calib, std::nullopt, os);
      if (camera_world) pipeline::transformWorld(&res, world_from_left);
    } catch (const Error& e) {
      // One scene the chain cannot take (the marker misread, say) is a result, not the end
      // of the run: its books count as not found.
      const eval::SceneScore sc = eval::scoreScene(r.truth, {}, match);
      std::printf("scene %d (%.0f lx): %zu books on the desk, the chain failed: %s\n", s, light.lux,
                  r.truth.books.size(), e.what());
      ++failed;
      required += sc.required;
      if (a.has("diagnose")) losses["chain failed"] += sc.required;
      continue;
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    sum_ms += ms;
    const eval::SceneScore sc = eval::scoreScene(r.truth, res.books, match);
    std::printf("scene %d (%.0f lx): %zu books on the desk, %d detected, %d false, %.1f ms\n", s,
                light.lux, r.truth.books.size(), sc.detections, sc.false_detections, ms);
    std::printf("  %-4s %-26s %-26s %8s %8s\n", "book", "position [m]", "truth [m]", "err [mm]", "psi err");
    for (const auto& e : sc.errors) {
      const auto& b = res.books[e.detection];
      const auto& t = r.truth.books[e.truth_id];
      std::printf("  %-4d (%7.4f,%7.4f,%7.4f) (%7.4f,%7.4f,%7.4f) %8.2f %7.2f°\n", b.id,
                  b.frame.origin[0], b.frame.origin[1], b.frame.origin[2], t.centre[0],
                  t.centre[1], t.centre[2], e.position_error_m * 1000, e.psi_error_deg);
      sum_pos += e.position_error_m;
      sum_psi += e.psi_error_deg;
      ++matched;
    }
    if (a.has("diagnose"))
      diagnose(eval::diagnoseScene(r.truth, res, match, 3.0 * rig.image_size.width / 1024.0),
               eval::diagnoseFalseDetections(r.truth, res.books, match));
    if (res.desk_plane && res.desk_source != pipeline::DeskSource::kNone) {
      // The simulated desk top is the plane Z = top_z: the desk plane's tilt from it, and its
      // height above it at the desk's centre (n . X = d).
      const stereo::Plane& d = *res.desk_plane;
      const double tilt = std::acos(std::min(1.0, std::abs(d.n[2]) / cv::norm(d.n))) * 180 / CV_PI;
      const double cx = 0.5 * (scene.desk.x_near + scene.desk.x_far);
      const double cy = 0.5 * (scene.desk.y_left + scene.desk.y_right);
      const double dz = (d.d - d.n[0] * cx - d.n[1] * cy) / d.n[2] - scene.desk.top_z;
      const bool stereo = res.desk_source == pipeline::DeskSource::kStereo;
      std::printf("  desk %s: %.2f deg from level, %+.1f mm at its centre\n",
                  stereo ? "measured in stereo" : "plane from the marker", tilt, 1000 * dz);
      DeskStats& st = desk_stats[stereo ? 1 : 0];
      ++st.scenes;
      st.sum_tilt += tilt;
      st.max_tilt = std::max(st.max_tilt, tilt);
      st.sum_dz += std::abs(dz);
      st.max_dz = std::max(st.max_dz, std::abs(dz));
    }
    required += sc.required;
    found += sc.found;
    detections += sc.detections;
    falses += sc.false_detections;
  }
  auto printDiagnosis = [&] {
    if (!a.has("diagnose")) return;
    std::printf("where the books that had to be found went:\n");
    for (const auto& [name, count] : losses) std::printf("  %-30s %d\n", name.c_str(), count);
    std::printf("what the false detections are:\n");
    for (const auto& [name, count] : false_kinds) std::printf("  %-44s %d\n", name.c_str(), count);
  };
  if (a.has("left-only")) {
    std::printf("\nsummary over %d scene(s) at %.0f lx, left image alone: found %d of %d books "
                "(%.1f %%), %d of %d detections false, %.1f ms per image\n",
                n, light.lux, found, required, required ? 100.0 * found / required : 100.0, falses,
                detections, n > failed ? sum_ms / (n - failed) : 0.0);
    printDiagnosis();
    return 0;
  }
  std::printf("\nsummary over %d scene(s) at %.0f lx: found %d of %d books (%.1f %%), %d of %d "
              "detections false, mean position error %.2f mm, mean psi error %.2f deg, "
              "%.1f ms per stereo pair\n",
              n, light.lux, found, required, required ? 100.0 * found / required : 100.0, falses,
              detections, matched ? 1000 * sum_pos / matched : 0.0, matched ? sum_psi / matched : 0.0,
              n > failed ? sum_ms / (n - failed) : 0.0);
  if (failed) std::printf("the chain failed on %d of the %d scenes\n", failed, n);
  for (int k = 0; k < 2; ++k) {
    const DeskStats& st = desk_stats[k];
    if (st.scenes)
      std::printf("desk %s in %d scene(s): %.2f deg from level on average (at most %.2f), %.1f mm "
                  "off in height at its centre (at most %.1f)\n",
                  k ? "measured in stereo" : "plane from the marker", st.scenes,
                  st.sum_tilt / st.scenes, st.max_tilt, 1000 * st.sum_dz / st.scenes,
                  1000 * st.max_dz);
  }
  printDiagnosis();
  return 0;
}

}  // namespace rovis::cli
