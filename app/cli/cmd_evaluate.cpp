// rovis-cli evaluate: the paper's Section V on the simulator (core/eval/evaluation.h).
#include <cstdio>
#include <functional>
#include <iostream>
#include <sstream>

#include "cli/chain_args.h"
#include "cli/commands.h"
#include "common/error.h"
#include "eval/closed_loop_method.h"
#include "eval/evaluation.h"
#include "eval/evaluation_report.h"

namespace rovis::cli {

namespace {

using MethodFactory =
    std::function<eval::Method(const pipeline::ChainOptions&, const control::QualityOptions&)>;

// Every method `--methods` can name, in report order. Adding one is one line here.
const std::vector<std::pair<std::string, MethodFactory>>& availableMethods() {
  static const std::vector<std::pair<std::string, MethodFactory>> m = {
      {"open", [](const pipeline::ChainOptions& o, const control::QualityOptions&) { return eval::openLoopMethod(o); }},
      {"median", [](const pipeline::ChainOptions& o, const control::QualityOptions&) { return eval::medianMethod(o); }},
      {"otsu", [](const pipeline::ChainOptions& o, const control::QualityOptions&) { return eval::otsuMethod(o); }},
      {eval::kClosedLoopName, [](const pipeline::ChainOptions& o, const control::QualityOptions& q) {
         return eval::closedLoopMethod(o, q);
       }},
  };
  return m;
}

const char* kDefaultMethods = "open,closed,median,otsu";

std::string methodNames() {
  std::string s;
  for (const auto& [name, f] : availableMethods()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

std::string helpText() {
  return "usage: rovis-cli evaluate [--pairs N] [--seed S] [--out DIR] [--methods LIST]\n"
         "                          [--min-lux L] [--max-lux L] [options]\n"
         "Reproduces the paper's Section V on the simulator: N stereo pairs of scenes drawn from\n"
         "30 distinct books (with occlusion, stacks and other objects), illumination spread\n"
         "log-uniformly (stratified) over [min-lux, max-lux] with a random share of daylight,\n"
         "each pair run with every method. Writes DIR/report.md (Table II layout, detection\n"
         "rates per illumination band, the paper's figures as reference), DIR/books.csv,\n"
         "DIR/pairs.csv and PNG plots; existing files are replaced only when the run completes.\n"
         "  --pairs N        stereo pairs, [1, 100000] (default 200)\n"
         "  --seed S         sweep seed: scenes, illumination, daylight, noise (default 1)\n"
         "  --out DIR        output folder (default evaluation)\n"
         "  --methods LIST   comma-separated, from: " +
         methodNames() + "\n                   (default " + kDefaultMethods +
         ")\n"
         "                   open: fixed thresholds; closed: T_H, T_HG where the quality y is\n"
         "                   largest (extremum seeking per pair); median: T_H = 1.33 m,\n"
         "                   T_L = 0.67 m (m the ROI's median grey level); otsu: T_H = Otsu,\n"
         "                   T_L = T_H / 2\n"
         "  --min-lux L      lowest illumination, [1, 100000] (default 15)\n"
         "  --max-lux L      highest illumination, [1, 100000] (default 1200)\n"
         "  --n-max N        N_max of the closed loop's quality measure (default 100)\n"
         "The chain options set the open loop's thresholds and the fixed Hough threshold of\n"
         "median and otsu:\n" +
         chainUsage();
}

std::vector<eval::Method> parseMethods(const std::string& list, const pipeline::ChainOptions& base,
                                       const control::QualityOptions& quality) {
  std::vector<eval::Method> out;
  std::stringstream ss(list);
  std::string name;
  std::set<std::string> seen;
  while (std::getline(ss, name, ',')) {
    if (name.empty())
      throw Error(ErrorCode::kBadArgument, "--methods has an empty entry: '" + list + "'");
    if (!seen.insert(name).second)
      throw Error(ErrorCode::kBadArgument, "--methods names '" + name + "' twice");
    const MethodFactory* factory = nullptr;
    for (const auto& [n, f] : availableMethods())
      if (n == name) factory = &f;
    if (!factory)
      throw Error(ErrorCode::kBadArgument,
                  "--methods: unknown method '" + name + "' (choose from " + methodNames() + ")");
    out.push_back((*factory)(base, quality));
  }
  if (out.empty() || list.back() == ',')
    throw Error(ErrorCode::kBadArgument, "--methods needs a comma-separated list of methods");
  return out;
}

}  // namespace

int runEvaluate(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "--help") {
    std::cout << helpText();
    return 0;
  }
  std::set<std::string> keys = chainKeys();
  keys.insert({"pairs", "seed", "out", "methods", "min-lux", "max-lux", "n-max"});
  const Args a(argv, keys, chainFlags());
  eval::SweepOptions sweep;
  sweep.pairs = a.integer("pairs", sweep.pairs, 1, 100000);
  sweep.seed = static_cast<uint64_t>(a.integer("seed", 1, 0, 2000000000));
  sweep.min_lux = a.number("min-lux", sweep.min_lux, 1, 100000);
  sweep.max_lux = a.number("max-lux", sweep.max_lux, 1, 100000);
  if (sweep.min_lux > sweep.max_lux)
    throw Error(ErrorCode::kBadArgument, "--min-lux (" + a.str("min-lux", "15") +
                                             ") must not exceed --max-lux (" +
                                             a.str("max-lux", "1200") + ")");
  sweep.check();
  const pipeline::ChainOptions base = chainOptions(a);
  control::QualityOptions quality;
  quality.n_max = a.integer("n-max", quality.n_max, 1, 100000);
  const std::vector<eval::Method> methods =
      parseMethods(a.str("methods", kDefaultMethods), base, quality);
  const std::string out = a.str("out", "evaluation");
  eval::prepareOutputDir(out);  // fail now, not after the run

  std::string command = "rovis-cli evaluate";
  for (const auto& s : argv) command += " " + s;
  const eval::EvaluationRun run = eval::runEvaluation(
      sweep, methods, [&](const eval::PairSpec& p, const std::vector<eval::PairRow>& rows) {
        std::fprintf(stderr, "pair %d/%d %7.1f lx daylight %.2f:", p.index + 1, sweep.pairs,
                     p.light.lux, p.light.daylight_fraction);
        for (const auto& r : rows)
          std::fprintf(stderr, "  %s %d/%d found, %d false, %.0f ms%s", r.method.c_str(), r.found,
                       r.required, r.false_detections, r.time_ms,
                       r.error.empty() ? "" : " (failed)");
        std::fprintf(stderr, "\n");
      });
  eval::writeEvaluation(run, out, command);

  for (const eval::MethodSummary& s : eval::summarize(run)) {
    std::printf(
        "%-8s found %d of %d books (%.1f %%), %d of %d detections false (%.1f %%), "
        "mean/max 3D error %.2f/%.2f mm, mean/max psi error %.2f/%.2f deg, %.0f ms/pair\n",
        s.method.c_str(), s.overall.found, s.overall.required, 100 * s.overall.detectionRate(),
        s.overall.false_detections, s.overall.detections, 100 * s.overall.falseRate(),
        1000 * s.errors.position.mean, 1000 * s.errors.position.max, s.errors.psi.mean,
        s.errors.psi.max, s.mean_ms);
  }
  std::printf("%d pairs in %.0f s; report: %s/report.md\n", sweep.pairs, run.seconds, out.c_str());
  return 0;
}

}  // namespace rovis::cli
