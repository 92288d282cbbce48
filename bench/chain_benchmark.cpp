// Timing of the recognition chain on one simulated 1024x768 stereo pair, single-threaded.
//   cmake --build build --target rovis_bench && build/bench/rovis_bench
#include <benchmark/benchmark.h>

#include <map>

#include <opencv2/core/utility.hpp>

#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"

namespace {

struct Pair {
  cv::Mat left, right;
  rovis::camera::StereoCalibration calib;
};

const Pair& scenePair(int seed) {
  static std::map<int, Pair> cache;
  auto it = cache.find(seed);
  if (it != cache.end()) return it->second;
  const rovis::sim::RigOptions rig;
  const auto scene = rovis::sim::generateScene(static_cast<uint64_t>(seed));
  const auto r = rovis::sim::renderStereo(scene, rig, {}, {}, static_cast<uint64_t>(seed));
  return cache[seed] = {r.left, r.right, rovis::sim::rigCalibration(rig)};
}

void BM_FullChainStereoPair(benchmark::State& state) {
  cv::setNumThreads(1);
  const Pair& p = scenePair(static_cast<int>(state.range(0)));
  rovis::pipeline::ChainOptions o;
  o.find_occluded = state.range(1) != 0;  // the search for books under books (its cost)
  size_t books = 0;
  for (auto _ : state) {
    const auto res = rovis::pipeline::recognizeStereo(p.left, p.right, p.calib, std::nullopt, o);
    books = res.books.size();
    benchmark::DoNotOptimize(books);
  }
  state.counters["books"] = static_cast<double>(books);
}
BENCHMARK(BM_FullChainStereoPair)
    ->ArgNames({"scene", "occlusion_search"})
    ->ArgsProduct({{1, 2, 3}, {1, 0}})
    ->Unit(benchmark::kMillisecond);

void BM_SimulatorRenderPair(benchmark::State& state) {
  cv::setNumThreads(1);
  const rovis::sim::RigOptions rig;
  const auto scene = rovis::sim::generateScene(1);
  for (auto _ : state) {
    auto r = rovis::sim::renderStereo(scene, rig, {}, {}, 1);
    benchmark::DoNotOptimize(r.left.data);
  }
}
BENCHMARK(BM_SimulatorRenderPair)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
