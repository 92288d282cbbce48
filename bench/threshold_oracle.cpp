// What the thresholds could give at most, per illumination band of the evaluation sweep
// (docs/paper-notes.md, "Closed loop"): every pair of one band is run through the chain at
// T_H = 10, 15, ..., 120 (T_L = 0.4 T_H, default T_HG), and the books found are summed per T_H
// (the best fixed T_H for the band) and per pair at its own best T_H (an oracle no method can
// reach). Compare with the closed loop's row of docs/evaluation/report.md.
//
//   build/bench/rovis_threshold_oracle BAND [PAIRS]   BAND: dark, dim, normal or bright;
//                                                      PAIRS: the sweep's size (default 200)
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "common/error.h"
#include "eval/evaluation.h"
#include "eval/scene_evaluation.h"
#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"

using namespace rovis;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s dark|dim|normal|bright [pairs]\n", argv[0]);
    return 2;
  }
  const std::string band = argv[1];
  bool known = false;
  for (const auto& b : eval::illuminationBands()) known = known || b.name == band;
  if (!known) {
    std::fprintf(stderr, "unknown band '%s' (dark, dim, normal or bright)\n", band.c_str());
    return 2;
  }
  eval::SweepOptions sweep;
  sweep.pairs = argc > 2 ? std::atoi(argv[2]) : 200;
  try {
    const auto specs = eval::makeSweep(sweep);
    const sim::SceneOptions scenes = eval::sweepSceneOptions(sweep);
    const sim::RigOptions rig;
    const camera::StereoCalibration calib = sim::rigCalibration(rig);
    std::map<int, int> per_th;
    int oracle = 0, required = 0;
    for (const auto& p : specs) {
      if (eval::illuminationBands()[static_cast<size_t>(eval::bandOf(p.light.lux))].name != band) continue;
      const sim::Scene scene = sim::generateScene(p.scene_seed, scenes);
      const sim::StereoRender r = sim::renderStereo(scene, rig, p.light, {}, p.noise_seed);
      // Books that must be found (scoreScene with no detections), also when a run throws.
      const int req = eval::scoreScene(r.truth, {}).required;
      int best = 0;
      std::printf("pair %3d %6.1f lx:", p.index, p.light.lux);
      for (int th = 10; th <= 120; th += 5) {
        pipeline::ChainOptions o;
        o.boundary.canny_high = th;
        int found = 0;
        try {
          const auto res = pipeline::recognizeStereo(r.left, r.right, calib, std::nullopt, o);
          const auto sc = eval::scoreScene(r.truth, res.books);
          found = sc.found;
        } catch (const Error&) {  // the marker lost in the dark: nothing found
        }
        per_th[th] += found;
        best = std::max(best, found);
        std::printf(" %d", found);
      }
      std::printf(" / %d\n", req);
      oracle += best;
      required += req;
    }
    int best_th = 0, best_found = -1;
    for (const auto& [th, found] : per_th) {
      std::printf("T_H %3d: %d of %d books\n", th, found, required);
      if (found > best_found) best_th = th, best_found = found;
    }
    std::printf("band %s: best fixed T_H %d finds %d, each pair at its best T_H %d, of %d books\n",
                band.c_str(), best_th, best_found, oracle, required);
  } catch (const Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
