// The sweep, the runner and the statistics of the Section V evaluation (see evaluation.h).
#include "eval/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "common/error.h"

namespace rovis::eval {
namespace {

[[noreturn]] void bad(const std::string& m) { throw Error(ErrorCode::kBadArgument, m); }

// The sweep's own random numbers: raw 64-bit splitmix steps turned into reals here, so that the
// sweep is the same with every standard library (as the simulator's are).
uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
uint64_t draw(uint64_t seed, uint64_t index, uint64_t stream) {
  return splitmix64(splitmix64(seed ^ (stream * 0xD6E8FEB86659FD93ull)) + index);
}
double unit(uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }  // [0, 1)

}  // namespace

void SweepOptions::check() const {
  if (pairs < 1 || pairs > 100000)
    bad("the sweep needs 1 to 100000 pairs, got " + std::to_string(pairs));
  if (!(std::isfinite(min_lux) && std::isfinite(max_lux) && min_lux >= 1 && max_lux <= 100000 &&
        min_lux <= max_lux))
    bad("the sweep's illumination needs 1 <= min_lux <= max_lux <= 100000 lx");
  if (!(min_daylight >= 0 && max_daylight <= 1 && min_daylight <= max_daylight))
    bad("the sweep's daylight share needs 0 <= min_daylight <= max_daylight <= 1");
  if (!(window_gradient >= 0 && window_gradient <= 1)) bad("window_gradient must be in [0, 1]");
  if (catalog_size < max_books) bad("the catalog must hold at least max_books books");
  if (min_books < 1 || max_books < min_books || max_books > 5)
    bad("the sweep needs 1 <= min_books <= max_books <= 5");
}

sim::SceneOptions sweepSceneOptions(const SweepOptions& s) {
  sim::SceneOptions o;
  o.min_books = s.min_books;
  o.max_books = s.max_books;
  o.catalog = sim::libraryCatalog(s.catalog_size, s.catalog_seed);
  return o;
}

std::vector<PairSpec> makeSweep(const SweepOptions& s) {
  s.check();
  std::vector<PairSpec> out;
  const double a = std::log(s.min_lux), b = std::log(s.max_lux);
  for (int i = 0; i < s.pairs; ++i) {
    PairSpec p;
    p.index = i;
    p.scene_seed = draw(s.seed, i, 1) >> 16;  // 48 bits: readable in the CSV
    p.noise_seed = draw(s.seed, i, 2);
    const double u = (i + unit(draw(s.seed, i, 3))) / s.pairs;
    p.light.lux = std::clamp(std::exp(a + (b - a) * u), s.min_lux, s.max_lux);
    p.light.daylight_fraction =
        s.min_daylight + (s.max_daylight - s.min_daylight) * unit(draw(s.seed, i, 4));
    p.light.window_gradient = s.window_gradient;
    out.push_back(p);
  }
  return out;
}

const std::array<Band, kBandCount>& illuminationBands() {
  static const std::array<Band, kBandCount> b = {Band{"dark", 15, 60}, Band{"dim", 60, 200},
                                                 Band{"normal", 200, 700},
                                                 Band{"bright", 700, 1200}};
  return b;
}

int bandOf(double lux) {
  const auto& b = illuminationBands();
  for (int i = 0; i + 1 < kBandCount; ++i)
    if (lux < b[i].hi_lux) return i;
  return kBandCount - 1;
}

EvaluationRun runEvaluation(const SweepOptions& sweep, const std::vector<Method>& methods,
                            const EvaluationProgress& progress, const MatchOptions& match) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  if (methods.empty()) bad("no thresholding method to evaluate");
  EvaluationRun run;
  run.sweep = sweep;
  std::set<std::string> names;
  for (const auto& m : methods) {
    if (!m.run) bad("method '" + m.name + "' cannot be run");
    if (!names.insert(m.name).second) bad("method '" + m.name + "' given twice");
    run.methods.push_back(m.name);
  }
  const std::vector<PairSpec> specs = makeSweep(sweep);
  const sim::SceneOptions scene_options = sweepSceneOptions(sweep);
  const sim::RigOptions rig;
  const camera::StereoCalibration calib = sim::rigCalibration(rig);

  for (const PairSpec& p : specs) {
    const sim::Scene scene = sim::generateScene(p.scene_seed, scene_options);
    const sim::StereoRender r = sim::renderStereo(scene, rig, p.light, {}, p.noise_seed);
    std::vector<PairRow> rows;
    for (const Method& m : methods) {
      PairRow row;
      row.pair = p.index;
      row.scene_seed = p.scene_seed;
      row.lux = p.light.lux;
      row.daylight = p.light.daylight_fraction;
      row.method = m.name;
      row.books_on_desk = static_cast<int>(r.truth.books.size());
      row.clutter = r.truth.clutter_count;
      pipeline::StereoResult res;
      const auto t0 = Clock::now();
      try {
        res = m.run(r.left, r.right, calib, &row.info);
      } catch (const Error& e) {
        row.error = e.what();
      } catch (const cv::Exception& e) {
        row.error = "OpenCV error: " + e.err;
      }
      row.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      const SceneScore sc = scoreScene(r.truth, res.books, match);
      std::vector<BookDiagnosis> diagnosis;
      if (row.error.empty()) diagnosis = diagnoseScene(r.truth, res, match);
      for (const FalseDiagnosis& f : diagnoseFalseDetections(r.truth, res.books, match))
        row.false_kinds.push_back(f.kind);
      row.required = sc.required;
      row.found = sc.found;
      row.detections = sc.detections;
      row.false_detections = sc.false_detections;
      for (const sim::BookTruth& t : r.truth.books) {
        BookRow b;
        b.pair = p.index;
        b.lux = p.light.lux;
        b.daylight = p.light.daylight_fraction;
        b.method = m.name;
        b.truth_id = t.id;
        b.catalog_index = scene.objects[t.id].catalog_index;
        b.title = t.title;
        b.occluded = std::max(t.occluded_left, t.occluded_right);
        b.stacked = t.stacked;
        b.required = b.occluded < match.max_occlusion &&
                     std::min(t.in_image_left, t.in_image_right) >= match.min_in_image;
        b.info = row.info;
        if (b.required && !row.error.empty()) b.loss = "method failed";
        for (const BookDiagnosis& d : diagnosis)
          if (d.truth_id == t.id) b.loss = lossName(d.loss);
        for (const BookError& e : sc.errors) {
          if (e.truth_id != t.id) continue;
          b.matched = true;
          b.position_error = e.position_error;
          b.position_error_m = e.position_error_m;
          b.psi_error_deg = e.psi_error_deg;
          b.corner_px = e.corner_px;
        }
        run.books.push_back(b);
      }
      rows.push_back(row);
      run.pairs.push_back(row);
    }
    if (progress) progress(p, rows);
  }
  run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return run;
}

ErrorStats absStats(const std::vector<double>& values) {
  ErrorStats s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  double sum = 0;
  for (double v : values) {
    sum += std::abs(v);
    s.max = std::max(s.max, std::abs(v));
  }
  s.mean = sum / s.n;
  if (s.n > 1) {
    double ss = 0;
    for (double v : values) ss += (std::abs(v) - s.mean) * (std::abs(v) - s.mean);
    s.std = std::sqrt(ss / (s.n - 1));
  }
  return s;
}

double Counts::detectionRate() const { return required ? double(found) / required : 1.0; }
double Counts::falseRate() const {
  return detections ? double(false_detections) / detections : 0.0;
}

namespace {

void add(Counts& c, const PairRow& r) {
  ++c.pairs;
  c.failed_pairs += !r.error.empty();
  c.required += r.required;
  c.found += r.found;
  c.detections += r.detections;
  c.false_detections += r.false_detections;
}

struct ErrorLists {
  std::vector<double> x, y, z, position, psi;
  void add(const BookRow& b) {
    x.push_back(b.position_error[0]);
    y.push_back(b.position_error[1]);
    z.push_back(b.position_error[2]);
    position.push_back(b.position_error_m);
    psi.push_back(b.psi_error_deg);
  }
  ErrorSet stats() const {
    return {absStats(x), absStats(y), absStats(z), absStats(position), absStats(psi)};
  }
};

}  // namespace

std::vector<MethodSummary> summarize(const EvaluationRun& run) {
  std::vector<MethodSummary> out;
  for (const std::string& name : run.methods) {
    MethodSummary s;
    s.method = name;
    double ms = 0, evaluations = 0;
    for (const PairRow& r : run.pairs) {
      if (r.method != name) continue;
      add(s.overall, r);
      add(s.bands[bandOf(r.lux)], r);
      ms += r.time_ms;
      evaluations += r.info.evaluations;
    }
    if (s.overall.pairs) {
      s.mean_ms = ms / s.overall.pairs;
      s.mean_evaluations = evaluations / s.overall.pairs;
    }
    ErrorLists all;
    std::array<ErrorLists, kBandCount> bands;
    for (const BookRow& b : run.books) {
      if (b.method != name || !b.matched) continue;
      all.add(b);
      bands[bandOf(b.lux)].add(b);
    }
    s.errors = all.stats();
    for (int i = 0; i < kBandCount; ++i) s.band_errors[i] = bands[i].stats();
    out.push_back(s);
  }
  return out;
}

}  // namespace rovis::eval
