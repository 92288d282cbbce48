// How the extremum-seeking controller's sampling was chosen (docs/paper-notes.md, "Closed
// loop"): on the scenes of the acceptance test (tests/core/control/controller_test.cpp) every
// T_H column is computed once, then the controller runs with several option sets on the cached
// columns (its evaluation count is its own, so the cache does not change what it reports).
//
//   build/bench/rovis_controller_study [first_seed [last_seed]]   (default 301 350, ~5 min)
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "control/extremum_seeking.h"
#include "eval/controller_scenes.h"

using namespace rovis;
using namespace rovis::control;

namespace {

struct Variant {
  std::string name;
  ControllerOptions options;
  int cold_ok = 0, warm_ok = 0, cold_evals = 0, warm_evals = 0;
};

Variant variant(int coarse, int warm_step, int starts, int initial, int radius = 0) {
  Variant v;
  v.options.coarse_th_step = coarse;
  v.options.warm_sweep_step = warm_step;
  v.options.refine_starts = starts;
  v.options.initial_step = initial;
  v.options.refine_radius = radius;
  v.name = "every " + std::to_string(coarse) + ", warm every " + std::to_string(warm_step) + ", " +
           std::to_string(starts) + " start(s), radius " + std::to_string(radius);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  const int first = argc > 1 ? std::atoi(argv[1]) : 301;
  const int last = argc > 2 ? std::atoi(argv[2]) : 350;
  if (first < 0 || last < first) {
    std::fprintf(stderr, "usage: rovis_controller_study [first_seed [last_seed]]\n");
    return 2;
  }
  std::vector<Variant> vs = {variant(8, 16, 1, 8), variant(4, 8, 3, 4), variant(4, 8, 3, 4, 3),
                             variant(4, 8, 4, 4, 3), variant(4, 8, 3, 4, 4), variant(4, 8, 4, 4, 4),
                             variant(5, 8, 4, 5, 4), variant(6, 8, 4, 6, 5)};
  int n = 0;
  for (int seed = first; seed <= last; ++seed, ++n) {
    const double lux = eval::controllerSceneLux(static_cast<uint64_t>(seed));
    QualityProbe probe(eval::controllerSceneInput(static_cast<uint64_t>(seed), lux));
    QualityProbe previous(eval::controllerSceneInput(static_cast<uint64_t>(seed), 0.6 * lux));
    const int floor = gradientFloor(probe.input(), {});
    double ymax = 0;
    for (int th = floor; th <= 255; ++th)
      for (int thg = 0; thg <= 100; ++thg) ymax = std::max(ymax, probe.y(th, thg));
    for (int th = 0; th <= 255; ++th) previous.y(th, 0);  // fills the column cache
    for (Variant& v : vs) {
      const ControllerResult cold = seekThresholds(probe, std::nullopt, v.options);
      const ControllerResult prev = seekThresholds(previous, std::nullopt, v.options);
      const ControllerResult warm = seekThresholds(probe, cv::Point(prev.canny_high, prev.hough), v.options);
      v.cold_ok += cold.y >= 0.95 * ymax;
      v.warm_ok += warm.y >= 0.95 * ymax;
      v.cold_evals += cold.evaluations;
      v.warm_evals += warm.evaluations;
    }
    std::fprintf(stderr, "seed %d done\n", seed);
  }
  std::printf("seeds %d-%d: scenes within 95 %% of the grid maximum over the searched T_H\n", first, last);
  for (const Variant& v : vs)
    std::printf("  %-36s cold %2d of %d (%.1f evaluations), warm %2d of %d (%.1f evaluations)\n",
                v.name.c_str(), v.cold_ok, n, double(v.cold_evals) / n, v.warm_ok, n,
                double(v.warm_evals) / n);
  return 0;
}
