// The quality surface y(T_H, T_HG) (full step-1 grid, 256 x 101 points) on the desk ROI of one
// simulated 1024x768 image, fast against the naive cv::Canny + cv::HoughLines loop in the same
// run, and the closed-loop controller per stereo pair. Single-threaded.
//   cmake --build build --target rovis_control_bench && build/bench/rovis_control_bench
// The naive surface takes minutes; --benchmark_filter=-Naive leaves it out.
#include <benchmark/benchmark.h>

#include <map>

#include <opencv2/core/utility.hpp>

#include "pipeline/recognition_chain.h"
#include "control/extremum_seeking.h"
#include "control/quality_surface.h"
#include "sim/desk_scene.h"

namespace {

struct Input {
  cv::Mat left, right;
  rovis::camera::StereoCalibration calib;
  rovis::ImageRoi roi;
  rovis::control::SurfaceInput surface;
};

const Input& sceneInput(int seed) {
  static std::map<int, Input> cache;
  auto it = cache.find(seed);
  if (it != cache.end()) return it->second;
  const rovis::sim::RigOptions rig;
  const auto r = rovis::sim::renderStereo(rovis::sim::generateScene(static_cast<uint64_t>(seed)), rig, {}, {},
                                          static_cast<uint64_t>(seed));
  Input in{r.left, r.right, rovis::sim::rigCalibration(rig), {}, {}};
  const rovis::pipeline::ChainOptions o;
  std::optional<rovis::roi::MarkerDetection> marker;
  in.roi = rovis::pipeline::findRoi(rovis::segmentation::toGrey(in.left), std::nullopt, o, &marker);
  in.surface = rovis::control::surfaceInput(in.left, in.roi, o.boundary);
  return cache[seed] = in;
}

rovis::control::SurfaceGrid gridWithStep(int step) {
  rovis::control::SurfaceGrid g;
  g.th_step = g.thg_step = step;
  return g;
}

// Args: scene, grid step (1 = the full 256 x 101 grid).
void BM_SurfaceFast(benchmark::State& state) {
  cv::setNumThreads(1);
  const Input& in = sceneInput(static_cast<int>(state.range(0)));
  const auto grid = gridWithStep(static_cast<int>(state.range(1)));
  double ymax = 0;
  for (auto _ : state) {
    const auto s = rovis::control::fastSurface(in.surface, grid);
    ymax = s.maximum();
    benchmark::DoNotOptimize(ymax);
  }
  state.counters["y_max"] = ymax;
  state.counters["roi_px"] = in.surface.area;
}
BENCHMARK(BM_SurfaceFast)->Args({1, 1})->Args({2, 1})->Args({3, 1})->Args({1, 4})->Unit(benchmark::kMillisecond);

// The obvious loop (cv::Canny, cv::HoughLines and the explain-away at every grid point), on the
// step-4 grid (64 x 26 points, next to BM_SurfaceFast/1/4) and on the full grid (minutes).
void BM_SurfaceNaive(benchmark::State& state) {
  cv::setNumThreads(1);
  const Input& in = sceneInput(static_cast<int>(state.range(0)));
  const auto grid = gridWithStep(static_cast<int>(state.range(1)));
  double ymax = 0;
  for (auto _ : state) {
    const auto s = rovis::control::naiveSurface(in.surface, grid);
    ymax = s.maximum();
    benchmark::DoNotOptimize(ymax);
  }
  state.counters["y_max"] = ymax;
}
BENCHMARK(BM_SurfaceNaive)->Args({1, 4})->Args({1, 1})->Iterations(1)->Unit(benchmark::kMillisecond);

// The closed loop per stereo pair: the controller on the left image (cold start, and warm from
// the open-loop thresholds), then the chain with the thresholds it chose.
void BM_ClosedLoopStereoPair(benchmark::State& state) {
  cv::setNumThreads(1);
  const Input& in = sceneInput(static_cast<int>(state.range(0)));
  const bool warm = state.range(1) != 0;
  int evaluations = 0;
  for (auto _ : state) {
    rovis::pipeline::ChainOptions o;
    rovis::control::QualityProbe probe(rovis::control::surfaceInput(in.left, in.roi, o.boundary));
    const auto c = rovis::control::seekThresholds(
        probe, warm ? std::optional<cv::Point>(cv::Point(70, 40)) : std::nullopt);
    o.boundary.canny_high = c.canny_high;
    o.boundary.hough_threshold = c.hough;
    const auto r = rovis::pipeline::recognizeStereo(in.left, in.right, in.calib, std::nullopt, o);
    evaluations = c.evaluations;
    benchmark::DoNotOptimize(r.books.size());
  }
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_ClosedLoopStereoPair)->Args({1, 0})->Args({2, 0})->Args({1, 1})->Args({2, 1})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
