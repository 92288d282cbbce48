#include <cmath>
#include <cstdio>
#include <iostream>

#include "classify/min_distance_classifier.h"
#include "cli/args.h"
#include "cli/chain_args.h"
#include "cli/commands.h"
#include "common/error.h"
#include "sim/desk_scene.h"

namespace rovis::cli {

namespace {
const char* kHelp =
    "usage: rovis-cli train-classifier --out FILE [--scenes N] [--seed S]\n"
    "Labels the candidates of N simulated scenes (seeds S, S+1, ...; lux drawn from\n"
    "[15, 1200]) against the ground truth and writes the class means of the books and of the\n"
    "spurious candidates (the paper's a1 b1 c1, a2 b2 c2) to FILE.\n"
    "  --scenes N   number of scenes, [1, 100000] (default 200)\n"
    "  --seed S     first seed (default 100000, away from the test seeds)\n";
}

int runTrainClassifier(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "--help") {
    std::cout << kHelp;
    return 0;
  }
  std::set<std::string> keys = chainKeys();
  keys.insert({"out", "scenes", "seed"});
  const Args a(argv, keys);
  const std::string out = a.str("out");
  const int n = a.integer("scenes", 200, 1, 100000);
  const int first = a.integer("seed", 100000, 0, 2000000000);
  pipeline::ChainOptions o = chainOptions(a);
  const sim::RigOptions rig;
  std::vector<classify::BookFeatures> pos, neg;
  for (int s = first; s < first + n; ++s) {
    sim::Illumination light;
    // Spread over the paper's range, deterministic per seed.
    light.lux = 15.0 * std::pow(80.0, ((s * 2654435761u) % 1000) / 999.0);
    light.daylight_fraction = ((s * 40503u) % 100) / 99.0;
    const sim::Scene scene = sim::generateScene(static_cast<uint64_t>(s));
    const sim::StereoRender r = sim::renderStereo(scene, rig, light, {}, static_cast<uint64_t>(s));
    pipeline::ViewResult v;
    try {
      v = pipeline::recognizeView(r.left, std::nullopt, o);
    } catch (const Error&) {
      continue;  // marker lost in the dark: no ROI, no samples
    }
    const double roi_area = v.roi.area();
    for (const auto& c : v.candidates) {
      double best = 1e9;
      bool visible = false;
      for (const auto& t : r.truth.books) {
        const double d = maxCornerDistance(c.corners, t.corners_left);
        if (d < best) best = d, visible = std::max(t.occluded_left, t.occluded_right) < 0.3;
      }
      const auto f = classify::computeFeatures(c, roi_area);
      if (best <= 8.0 && visible)
        pos.push_back(f);
      else if (best > 20.0)
        neg.push_back(f);
    }
  }
  const classify::ClassifierOptions trained = classify::train(pos, neg);
  classify::saveClassifier(trained, out, static_cast<int>(pos.size()), static_cast<int>(neg.size()));
  std::printf("%zu positive and %zu negative samples from %d scenes\n", pos.size(), neg.size(), n);
  std::printf("positives: A_r %.4f  R_wh %.3f  R_px %.3f\n", trained.a1, trained.b1, trained.c1);
  std::printf("negatives: A_r %.4f  R_wh %.3f  R_px %.3f\n", trained.a2, trained.b2, trained.c2);
  std::printf("written to %s\n", out.c_str());
  return 0;
}

}  // namespace rovis::cli
