// The Section V evaluation: statistics on hand-made rows, bands, the sweep, the automatic
// thresholds, targets, and a tiny sweep end to end with its files.
#include "eval/evaluation.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "common/error.h"
#include "eval/evaluation_report.h"
#include "segmentation/boundary_segmentation.h"
#include "../../support/temp_dir.h"

namespace rovis::eval {
namespace {

namespace fs = std::filesystem;

BookRow book(const std::string& method, double lux, cv::Vec3d err, double psi,
             bool matched = true) {
  BookRow b;
  b.method = method;
  b.lux = lux;
  b.matched = matched;
  b.required = true;
  b.position_error = err;
  b.position_error_m = cv::norm(err);
  b.psi_error_deg = psi;
  return b;
}

PairRow pair(const std::string& method, double lux, int required, int found, int detections,
             int falses, double ms) {
  PairRow r;
  r.method = method;
  r.lux = lux;
  r.required = required;
  r.found = found;
  r.detections = detections;
  r.false_detections = falses;
  r.time_ms = ms;
  return r;
}

TEST(EvaluationStats, AbsStatsOfKnownValues) {
  const ErrorStats s = absStats({1, -2, 3, -4});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(5.0 / 3.0), 1e-12);  // sample deviation of 1, 2, 3, 4
  const ErrorStats one = absStats({-0.5});
  EXPECT_DOUBLE_EQ(one.max, 0.5);
  EXPECT_DOUBLE_EQ(one.std, 0);
  EXPECT_EQ(absStats({}).n, 0);
}

TEST(EvaluationStats, SummaryPerMethodAndBand) {
  EvaluationRun run;
  run.methods = {"a", "b"};
  // Method a: a dark pair (2 of 3 found, 1 of 3 reported false) and a bright one (1 of 1, none).
  run.pairs = {pair("a", 20, 3, 2, 3, 1, 10), pair("a", 900, 1, 1, 1, 0, 30),
               pair("b", 20, 3, 0, 0, 0, 5), pair("b", 900, 1, 1, 2, 1, 7)};
  run.pairs[2].error = "marker not in view";
  run.books = {
      book("a", 20, {0.001, -0.002, 0.003}, -1.0), book("a", 20, {-0.003, 0.0, 0.001}, 2.0),
      book("a", 20, {0.5, 0.5, 0.5}, 30, false),  // not matched: no error counted
      book("a", 900, {0.002, 0.004, -0.002}, 0.5), book("b", 900, {0.0, 0.001, 0.0}, 0.25)};
  const std::vector<MethodSummary> s = summarize(run);
  ASSERT_EQ(s.size(), 2u);
  const MethodSummary& a = s[0];
  EXPECT_EQ(a.method, "a");
  EXPECT_EQ(a.overall.pairs, 2);
  EXPECT_EQ(a.overall.required, 4);
  EXPECT_EQ(a.overall.found, 3);
  EXPECT_DOUBLE_EQ(a.overall.detectionRate(), 0.75);
  EXPECT_DOUBLE_EQ(a.overall.falseRate(), 0.25);
  EXPECT_DOUBLE_EQ(a.mean_ms, 20);
  EXPECT_EQ(a.errors.x.n, 3);
  EXPECT_DOUBLE_EQ(a.errors.x.max, 0.003);
  EXPECT_DOUBLE_EQ(a.errors.x.mean, 0.002);
  EXPECT_NEAR(a.errors.x.std, 0.001, 1e-12);
  EXPECT_DOUBLE_EQ(a.errors.y.max, 0.004);
  EXPECT_DOUBLE_EQ(a.errors.psi.max, 2.0);
  EXPECT_NEAR(a.errors.psi.mean, 3.5 / 3, 1e-12);
  EXPECT_EQ(a.bands[0].pairs, 1);
  EXPECT_NEAR(a.bands[0].detectionRate(), 2.0 / 3, 1e-12);
  EXPECT_EQ(a.bands[1].pairs, 0);
  EXPECT_EQ(a.bands[3].found, 1);
  EXPECT_EQ(a.band_errors[0].position.n, 2);
  EXPECT_EQ(a.band_errors[3].position.n, 1);
  const MethodSummary& b = s[1];
  EXPECT_EQ(b.overall.failed_pairs, 1);
  EXPECT_DOUBLE_EQ(b.overall.detectionRate(), 0.25);
  EXPECT_DOUBLE_EQ(b.bands[3].falseRate(), 0.5);
  EXPECT_DOUBLE_EQ(b.bands[0].falseRate(), 0.0);  // nothing reported
  EXPECT_EQ(b.errors.psi.n, 1);
}

// The report's account of the closed loop's large errors: counts, corner offsets, and the books
// hidden by 30 % or more among them; no figures for an empty group.
TEST(EvaluationReport, LargeErrorsAreCountedWithTheirCauses) {
  EvaluationRun run;
  run.methods = {kClosedLoopName};
  run.pairs = {pair(kClosedLoopName, 100, 3, 3, 3, 0, 10)};
  run.books = {book(kClosedLoopName, 100, {0.001, 0, 0}, 0.2), book(kClosedLoopName, 100, {0.003, 0, 0}, 5.0),
               book(kClosedLoopName, 100, {0.002, 0, 0}, 0.1)};
  run.books[0].corner_px = 0.5;
  run.books[1].corner_px = 0.7;
  run.books[1].occluded = 0.32;
  run.books[2].corner_px = 0.9;
  const std::string md = reportMarkdown(run, summarize(run), "x");
  EXPECT_NE(md.find("0 of the 3 matched books are more than 15 mm off;"), std::string::npos) << md;
  EXPECT_NE(md.find("1 of the 3 matched books have a Psi error above 4 degrees (worst left corner "
                    "0.7 px from the truth, median, against 0.7 px for all matched books; 1 of them "
                    "hidden by 30 % or more)"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("shows less of its cover to the plane fit"), std::string::npos);
  EXPECT_EQ(md.find("where the cover's plane does not move the corners"), std::string::npos);
}

TEST(EvaluationBands, EdgesBelongToTheUpperBand) {
  const auto& b = illuminationBands();
  EXPECT_STREQ(b[0].name, "dark");
  EXPECT_STREQ(b[3].name, "bright");
  EXPECT_EQ(bandOf(15), 0);
  EXPECT_EQ(bandOf(59.999), 0);
  EXPECT_EQ(bandOf(60), 1);
  EXPECT_EQ(bandOf(199.999), 1);
  EXPECT_EQ(bandOf(200), 2);
  EXPECT_EQ(bandOf(699.999), 2);
  EXPECT_EQ(bandOf(700), 3);
  EXPECT_EQ(bandOf(1200), 3);
  EXPECT_EQ(bandOf(3), 0);  // outside the paper's interval: the nearest band
  EXPECT_EQ(bandOf(50000), 3);
}

TEST(EvaluationSweep, StratifiedLogUniformAndDeterministic) {
  SweepOptions o;
  const std::vector<PairSpec> p = makeSweep(o), again = makeSweep(o);
  ASSERT_EQ(p.size(), 200u);
  const double la = std::log(15.0), lb = std::log(1200.0);
  std::array<int, kBandCount> per_band{};
  double lo_day = 1, hi_day = 0;
  std::set<uint64_t> scenes;
  for (int i = 0; i < 200; ++i) {
    const double u = (std::log(p[i].light.lux) - la) / (lb - la);
    EXPECT_GE(u, i / 200.0 - 1e-12) << i;  // pair i in stratum i
    EXPECT_LE(u, (i + 1) / 200.0 + 1e-12) << i;
    EXPECT_EQ(p[i].light.lux, again[i].light.lux);
    EXPECT_EQ(p[i].scene_seed, again[i].scene_seed);
    ++per_band[bandOf(p[i].light.lux)];
    lo_day = std::min(lo_day, p[i].light.daylight_fraction);
    hi_day = std::max(hi_day, p[i].light.daylight_fraction);
    scenes.insert(p[i].scene_seed);
  }
  EXPECT_EQ(scenes.size(), 200u);
  for (int k = 0; k < kBandCount; ++k) {
    const Band& b = illuminationBands()[k];
    const double expected = 200 * std::log(b.hi_lux / b.lo_lux) / (lb - la);
    EXPECT_NEAR(per_band[k], expected, 1.0) << b.name;
  }
  EXPECT_LT(lo_day, 0.05);
  EXPECT_GT(hi_day, 0.95);
  o.seed = 2;
  EXPECT_NE(makeSweep(o)[0].scene_seed, p[0].scene_seed);
  o.min_lux = 2000;
  o.max_lux = 10;
  EXPECT_THROW(makeSweep(o), Error);
  o = {};
  o.pairs = 0;
  EXPECT_THROW(o.check(), Error);
}

TEST(EvaluationMethods, RoiMedianAndOtsuUseTheMaskOnly) {
  cv::Mat grey(100, 100, CV_8UC1, cv::Scalar(50));
  grey(cv::Rect(0, 0, 100, 40)).setTo(200);   // 40 % bright inside the mask
  grey(cv::Rect(80, 0, 20, 100)).setTo(255);  // outside the mask: must not count
  ImageRoi roi;
  roi.rect = cv::Rect(0, 0, 100, 100);
  roi.mask = cv::Mat(100, 100, CV_8UC1, cv::Scalar(255));
  roi.mask(cv::Rect(80, 0, 20, 100)).setTo(0);
  EXPECT_DOUBLE_EQ(roiMedian(grey, roi), 50);  // 60 % of the masked pixels are 50
  const double t = roiOtsu(grey, roi);
  EXPECT_GE(t, 50);
  EXPECT_LT(t, 200);
  grey(cv::Rect(0, 0, 100, 70)).setTo(200);
  EXPECT_DOUBLE_EQ(roiMedian(grey, roi), 200);
  roi.mask.setTo(0);
  EXPECT_THROW(roiMedian(grey, roi), Error);
}

TEST(EvaluationMethods, ThresholdsComeFromTheLeftRoi) {
  SweepOptions o;
  o.pairs = 1;
  const PairSpec p = makeSweep(o)[0];
  const sim::StereoRender r =
      sim::renderStereo(sim::generateScene(p.scene_seed, sweepSceneOptions(o)), {}, p.light, {}, 3);
  const camera::StereoCalibration calib = sim::rigCalibration({});
  const pipeline::ChainOptions base;
  const cv::Mat grey = segmentation::toGrey(r.left);
  std::optional<roi::MarkerDetection> marker;
  const ImageRoi roi = pipeline::findRoi(grey, std::nullopt, base, &marker);
  MethodInfo info;
  medianMethod(base).run(r.left, r.right, calib, &info);
  EXPECT_NEAR(info.canny_high, std::max(1.0, 1.33 * roiMedian(grey, roi)), 1e-9);
  EXPECT_NEAR(info.low_ratio * info.canny_high, 0.67 * roiMedian(grey, roi), 1e-9);
  EXPECT_EQ(info.hough, base.boundary.hough_threshold);
  EXPECT_EQ(info.evaluations, 0);
  otsuMethod(base).run(r.left, r.right, calib, &info);
  EXPECT_NEAR(info.canny_high, std::max(1.0, roiOtsu(grey, roi)), 1e-9);
  EXPECT_DOUBLE_EQ(info.low_ratio, 0.5);
  openLoopMethod(base).run(r.left, r.right, calib, &info);
  EXPECT_DOUBLE_EQ(info.canny_high, base.boundary.canny_high);
  EXPECT_DOUBLE_EQ(info.low_ratio, base.boundary.low_ratio);
}

MethodSummary closedSummary(double rate, double mean_mm, double max_mm, double mean_psi,
                            double max_psi) {
  MethodSummary s;
  s.method = kClosedLoopName;
  for (auto& b : s.bands) b.pairs = 10, b.required = 100, b.found = static_cast<int>(rate * 100);
  s.overall = s.bands[0];
  s.errors.position = {50, max_mm / 1000, mean_mm / 1000, 0};
  s.errors.psi = {50, max_psi, mean_psi, 0};
  return s;
}

TEST(EvaluationTargets, MetOnlyWithTheNumbers) {
  MethodSummary other = closedSummary(0.9, 3, 9, 0.5, 2);
  std::vector<MethodSummary> s = {closedSummary(0.98, 4, 14, 0.8, 3.5), other, other, other};
  s[1].method = "open", s[2].method = "median", s[3].method = "otsu";
  std::vector<TargetCheck> t = checkTargets(s);
  ASSERT_EQ(t.size(), 7u);
  for (const auto& c : t) {
    EXPECT_TRUE(c.evaluated) << c.target;
    EXPECT_TRUE(c.met) << c.target << ": " << c.measured;
    EXPECT_FALSE(c.measured.empty());
  }
  s[0].bands[3].found = 96;  // the bright band below 97 %, still above the others' 90 %
  s[0].errors.psi.max = 4.5;
  t = checkTargets(s);
  EXPECT_FALSE(t[0].met);
  EXPECT_TRUE(t[3].met);
  EXPECT_FALSE(t[4].met);
  EXPECT_TRUE(t[6].met);  // 96 % still beats 90 %
  s[3].bands[0].found = 99;
  EXPECT_FALSE(checkTargets(s)[5].met) << "Otsu is better in the dark band";
  const std::vector<TargetCheck> open = checkTargets(s, "open");
  ASSERT_EQ(open.size(), 5u) << "no comparison with itself";
  EXPECT_FALSE(open[0].met);  // 90 % found
  EXPECT_TRUE(open[1].met);   // 3 mm mean
  EXPECT_TRUE(open[2].met);   // 9 mm max
  // A closed-loop-only run (evaluate --methods closed): the limits are checked, the comparisons
  // say what the run lacks.
  const std::vector<TargetCheck> alone = checkTargets({s[0]});
  ASSERT_EQ(alone.size(), 7u);
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(alone[static_cast<size_t>(k)].evaluated) << alone[static_cast<size_t>(k)].target;
  EXPECT_FALSE(alone[5].evaluated);
  EXPECT_EQ(alone[5].why_not, "the run lacks one of open, median and otsu");
  s.erase(s.begin());
  for (const auto& c : checkTargets(s)) {
    EXPECT_FALSE(c.evaluated) << c.target;
    EXPECT_EQ(c.why_not, std::string("no method `") + kClosedLoopName + "` in this run") << c.target;
  }
}

// Splits one CSV line (RFC 4180 quotes).
std::vector<std::string> csvSplit(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
      out.back() += '"', ++i;
    else if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

std::vector<std::vector<std::string>> readCsv(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(f, line)) rows.push_back(csvSplit(line));
  return rows;
}

TEST(EvaluationRunner, TinySweepEndToEnd) {
  SweepOptions o;
  o.pairs = 3;
  o.seed = 7;
  int progress = 0;
  const EvaluationRun run =
      runEvaluation(o, {openLoopMethod()}, [&](const PairSpec& p, const auto& rows) {
        EXPECT_EQ(p.index, progress++);
        EXPECT_EQ(rows.size(), 1u);
      });
  EXPECT_EQ(progress, 3);
  ASSERT_EQ(run.pairs.size(), 3u);
  int books = 0, found = 0;
  for (const PairRow& r : run.pairs) {
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_GE(r.books_on_desk, 1);
    EXPECT_LE(r.books_on_desk, 5);
    EXPECT_DOUBLE_EQ(r.info.canny_high, 70);
    EXPECT_GT(r.time_ms, 0);
    books += r.books_on_desk;
    found += r.found;
  }
  ASSERT_EQ(static_cast<int>(run.books.size()), books);
  int matched_required = 0;
  for (const BookRow& b : run.books) {
    EXPECT_GE(b.catalog_index, 0);
    EXPECT_LT(b.catalog_index, 30);
    matched_required += b.matched && b.required;
    if (b.matched) {
      EXPECT_LE(b.corner_px, 8.0);
    }
    // Every book that had to be found says where it went; the others say nothing.
    if (b.required) {
      EXPECT_FALSE(b.loss.empty());
      if (b.matched) {
        EXPECT_EQ(b.loss, "found");
      } else {
        EXPECT_NE(b.loss, "found");
      }
    } else {
      EXPECT_TRUE(b.loss.empty()) << b.loss;
    }
  }
  EXPECT_EQ(matched_required, found);
  EXPECT_THROW(runEvaluation(o, {}), Error);
  EXPECT_THROW(runEvaluation(o, {openLoopMethod(), openLoopMethod()}), Error);

  const rovis::test::TempDir temp("eval_test");
  const fs::path& dir = temp.path();
  std::ofstream(dir / "report.md") << "old report\n";
  writeEvaluation(run, dir.string(), "rovis-cli evaluate --pairs 3 --test");
  for (const std::string& f : evaluationFiles()) EXPECT_TRUE(fs::exists(dir / f)) << f;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  std::stringstream md;
  md << std::ifstream(dir / "report.md").rdbuf();
  EXPECT_NE(md.str().find("rovis-cli evaluate --pairs 3 --test"), std::string::npos);
  EXPECT_NE(md.str().find("paper, ROVIS (closed loop)"), std::string::npos);
  EXPECT_NE(md.str().find("0.6294"), std::string::npos) << "the paper's open-loop max X_e";
  EXPECT_EQ(md.str().find("old report"), std::string::npos);

  // The closed loop's misses are explained by stage (here the open loop's rows stand in for it).
  EvaluationRun as_closed = run;
  for (auto& b : as_closed.books) b.method = kClosedLoopName;
  for (auto& p : as_closed.pairs) p.method = kClosedLoopName;
  as_closed.methods = {kClosedLoopName};
  const std::string why = reportMarkdown(as_closed, summarize(as_closed), "x");
  EXPECT_NE(why.find("## Why the closed loop misses its targets"), std::string::npos);
  int missed = 0;
  for (const BookRow& b : run.books) missed += b.required && !b.matched;
  if (missed > 0) {
    EXPECT_NE(why.find("| missed books | "), std::string::npos) << why;
  }

  const auto book_rows = readCsv(dir / "books.csv");
  ASSERT_EQ(book_rows.size(), run.books.size() + 1);
  for (const auto& r : book_rows) EXPECT_EQ(r.size(), book_rows[0].size());
  EXPECT_EQ(book_rows[0][0], "pair");
  EXPECT_EQ(book_rows[1][4], "open");
  EXPECT_EQ(book_rows[0].back(), "loss");
  const auto pair_rows = readCsv(dir / "pairs.csv");
  ASSERT_EQ(pair_rows.size(), 4u);
  for (const auto& r : pair_rows) EXPECT_EQ(r.size(), pair_rows[0].size());
  EXPECT_EQ(std::stoi(pair_rows[1][9]), run.pairs[0].found);  // "found" column
  for (const char* png : {"position_error.png", "psi_error.png", "detection_rate.png"}) {
    const cv::Mat img = cv::imread((dir / png).string());
    EXPECT_GT(img.cols, 600) << png;
    EXPECT_GT(img.rows, 400) << png;
  }
}

}  // namespace
}  // namespace rovis::eval
