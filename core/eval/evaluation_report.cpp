// report.md, books.csv, pairs.csv and the writing of the output folder (see evaluation_report.h).
#include "eval/evaluation_report.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "common/error.h"

namespace rovis::eval {
namespace {

namespace fs = std::filesystem;

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
std::string pct(double fraction) { return fmt(100.0 * fraction, 1) + " %"; }
std::string ratio(int a, int b) { return std::to_string(a) + " / " + std::to_string(b); }

const MethodSummary* find(const std::vector<MethodSummary>& s, const std::string& name) {
  for (const auto& m : s)
    if (m.method == name) return &m;
  return nullptr;
}

// Quoted when it holds a separator, a quote or a line break (RFC 4180).
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
std::string num(double v) {  // full precision, compact
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void tableTwo(std::ostringstream& md, const std::vector<MethodSummary>& summaries) {
  md << "| method | statistic | X_e [m] | Y_e [m] | Z_e [m] | Psi_e [deg] | books |\n"
     << "|---|---|---:|---:|---:|---:|---:|\n";
  for (const auto& s : summaries) {
    const ErrorSet& e = s.errors;
    const ErrorStats* c[4] = {&e.x, &e.y, &e.z, &e.psi};
    const char* names[3] = {"Max error", "Mean", "St. deviation"};
    for (int row = 0; row < 3; ++row) {
      md << "| " << (row == 0 ? s.method : "") << " | " << names[row];
      for (int k = 0; k < 4; ++k) {
        const double v = row == 0 ? c[k]->max : row == 1 ? c[k]->mean : c[k]->std;
        md << " | " << (c[k]->n ? fmt(v, k == 3 ? 2 : 4) : "-");
      }
      md << " | " << (row == 0 ? std::to_string(e.x.n) : "") << " |\n";
    }
  }
  for (const PaperTable* p : {&paperOpenLoop(), &paperClosedLoop()}) {
    const char* names[3] = {"Max error", "Mean", "St. deviation"};
    const double* rows[3] = {p->max, p->mean, p->std};
    for (int row = 0; row < 3; ++row) {
      md << "| " << (row == 0 ? std::string("*") + p->label + "*" : "") << " | " << names[row];
      for (int k = 0; k < 4; ++k) md << " | *" << fmt(rows[row][k], k == 3 ? 0 : 4) << "*";
      md << " | " << (row == 0 ? "*-*" : "") << " |\n";
    }
  }
}

void detectionTables(std::ostringstream& md, const std::vector<MethodSummary>& summaries) {
  const auto& bands = illuminationBands();
  md << "| method | pairs | found / required | detection rate | false / reported | false rate "
        "| mean / max 3D error [mm] | mean / max Psi_e [deg] | mean time per pair [ms] | "
        "failed pairs |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& s : summaries) {
    const Counts& c = s.overall;
    const ErrorSet& e = s.errors;
    md << "| " << s.method << " | " << c.pairs << " | " << ratio(c.found, c.required) << " | "
       << pct(c.detectionRate()) << " | " << ratio(c.false_detections, c.detections) << " | "
       << pct(c.falseRate()) << " | " << fmt(1000 * e.position.mean, 2) << " / "
       << fmt(1000 * e.position.max, 2) << " | " << fmt(e.psi.mean, 2) << " / " << fmt(e.psi.max, 2)
       << " | " << fmt(s.mean_ms, 1) << " | " << c.failed_pairs << " |\n";
  }
  auto perBand = [&](const char* title, auto cell) {
    md << "\n" << title << "\n\n| method |";
    for (const auto& b : bands) md << " " << b.name << " |";
    md << "\n|---|";
    for (size_t i = 0; i < bands.size(); ++i) md << "---:|";
    md << "\n";
    for (const auto& s : summaries) {
      md << "| " << s.method << " |";
      for (int i = 0; i < kBandCount; ++i) md << " " << cell(s, i) << " |";
      md << "\n";
    }
  };
  md << "\nPer illumination band (";
  for (int i = 0; i < kBandCount; ++i)
    md << (i ? ", " : "") << bands[i].name << " [" << bands[i].lo_lux << ", " << bands[i].hi_lux
       << (i + 1 < kBandCount ? ")" : "]");
  md << " lx; pairs per band: ";
  if (!summaries.empty())
    for (int i = 0; i < kBandCount; ++i) md << (i ? ", " : "") << summaries[0].bands[i].pairs;
  md << "):\n";
  perBand("Detection rate, found / required:", [](const MethodSummary& s, int i) {
    const Counts& c = s.bands[i];
    return c.pairs ? pct(c.detectionRate()) + " (" + ratio(c.found, c.required) + ")" : "-";
  });
  perBand("False detections, false / reported:", [](const MethodSummary& s, int i) {
    const Counts& c = s.bands[i];
    return c.pairs ? pct(c.falseRate()) + " (" + ratio(c.false_detections, c.detections) + ")"
                   : "-";
  });
  perBand("Mean / max 3D position error [mm] of the matched books:",
          [](const MethodSummary& s, int i) {
            const ErrorStats& p = s.band_errors[i].position;
            return p.n ? fmt(1000 * p.mean, 2) + " / " + fmt(1000 * p.max, 2) : "-";
          });
  perBand("Mean / max Psi_e [deg] of the matched books:", [](const MethodSummary& s, int i) {
    const ErrorStats& p = s.band_errors[i].psi;
    return p.n ? fmt(p.mean, 2) + " / " + fmt(p.max, 2) : "-";
  });
}

}  // namespace

const PaperTable& paperOpenLoop() {
  static const PaperTable t{"paper, open loop",
                            {0.6294, 0.2513, 0.7881, 34},
                            {0.0360, 0.0229, 0.0437, 15},
                            {0.1291, 0.1202, 0.2493, 8}};
  return t;
}

const PaperTable& paperClosedLoop() {
  static const PaperTable t{"paper, ROVIS (closed loop)",
                            {0.0127, 0.0054, 0.0069, 6},
                            {0.0101, 0.0134, 0.0011, 4},
                            {0.0043, 0.0045, 0.0038, 2}};
  return t;
}

std::vector<TargetCheck> checkTargets(const std::vector<MethodSummary>& summaries,
                                      const std::string& method) {
  std::vector<TargetCheck> out;
  const MethodSummary* m = find(summaries, method);
  const auto& bands = illuminationBands();
  auto limit = [&](const std::string& what, double measured, double bound, const char* unit,
                   int n) {
    TargetCheck t;
    t.target = what;
    t.evaluated = m != nullptr && n > 0;
    t.met = t.evaluated && measured <= bound;
    if (t.evaluated)
      t.measured = fmt(measured, 2) + " " + unit + " over " + std::to_string(n) + " books";
    else
      t.why_not = m ? "no book of method `" + method + "` was found" : "no method `" + method + "` in this run";
    out.push_back(t);
  };
  {
    TargetCheck t;
    t.target = "at least 97 % of the books found in every band";
    if (m) {
      t.evaluated = true;
      t.met = true;
      for (int i = 0; i < kBandCount; ++i) {
        const Counts& c = m->bands[i];
        if (!c.pairs) continue;
        t.met = t.met && c.detectionRate() >= 0.97;
        t.measured += std::string(t.measured.empty() ? "" : ", ") + bands[i].name + " " +
                      pct(c.detectionRate()) + " of " + std::to_string(c.required);
      }
    } else {
      t.why_not = "no method `" + method + "` in this run";
    }
    out.push_back(t);
  }
  const ErrorSet e = m ? m->errors : ErrorSet{};
  limit("mean 3D position error <= 5 mm", 1000 * e.position.mean, 5, "mm", e.position.n);
  limit("max 3D position error <= 15 mm", 1000 * e.position.max, 15, "mm", e.position.n);
  limit("mean Psi error <= 1 degree", e.psi.mean, 1, "deg", e.psi.n);
  limit("max Psi error <= 4 degrees", e.psi.max, 4, "deg", e.psi.n);
  if (method != kClosedLoopName) return out;
  for (int band : {0, kBandCount - 1}) {
    TargetCheck t;
    t.target = std::string("beats open loop, median and Otsu on detection rate in the ") +
               bands[band].name + " band";
    const MethodSummary* others[3] = {find(summaries, "open"), find(summaries, "median"),
                                      find(summaries, "otsu")};
    t.evaluated = m && m->bands[band].pairs > 0 && others[0] && others[1] && others[2];
    if (!m)
      t.why_not = "no method `" + method + "` in this run";
    else if (!(m->bands[band].pairs > 0))
      t.why_not = std::string("no pair in the ") + bands[band].name + " band";
    else if (!t.evaluated)
      t.why_not = "the run lacks one of open, median and otsu";
    if (t.evaluated) {
      t.met = true;
      t.measured = m->method + " " + pct(m->bands[band].detectionRate());
      for (const MethodSummary* o : others) {
        t.met = t.met && m->bands[band].detectionRate() > o->bands[band].detectionRate();
        t.measured += ", " + o->method + " " + pct(o->bands[band].detectionRate());
      }
    }
    out.push_back(t);
  }
  return out;
}

namespace {

// Why the closed loop misses: where its missed books were lost, per band, and what the books
// with large errors have in common (their outline's corner offset).
void whySection(std::ostringstream& md, const EvaluationRun& run) {
  const auto& bands = illuminationBands();
  const std::vector<std::string> stages = {lossName(Loss::kNoCandidate), lossName(Loss::kNotClassified),
                                           lossName(Loss::kNoRightOutline), lossName(Loss::kNotSelected),
                                           "method failed"};
  std::vector<std::array<int, kBandCount + 1>> count(stages.size());
  for (auto& c : count) c.fill(0);
  std::array<int, kBandCount + 1> missed{};
  std::vector<double> corner_all, corner_far, psi_far;
  int far = 0, matched = 0, psi_big = 0, far_hidden = 0, psi_hidden = 0;
  for (const BookRow& b : run.books) {
    if (b.method != kClosedLoopName) continue;
    if (b.matched) {
      ++matched;
      corner_all.push_back(b.corner_px);
      const bool hidden = b.occluded >= 0.3;
      if (b.position_error_m > 0.015) ++far, far_hidden += hidden, corner_far.push_back(b.corner_px);
      if (b.psi_error_deg > 4.0) ++psi_big, psi_hidden += hidden, psi_far.push_back(b.corner_px);
    }
    if (!b.required || b.matched) continue;
    const int band = bandOf(b.lux);
    ++missed[band];
    ++missed[kBandCount];
    for (size_t k = 0; k < stages.size(); ++k)
      if (b.loss == stages[k]) ++count[k][band], ++count[k][kBandCount];
  }
  md << "\n## Why the closed loop misses its targets\n\n";
  if (missed[kBandCount] == 0 && far == 0 && psi_big == 0) {
    md << "Nothing missed and no large errors in this run.\n";
    return;
  }
  md << "Where the books the closed loop did not find were lost (the stages of `rovis-cli demo "
        "--diagnose`: no candidate outline within 3 px of the truth, the right outline rejected by "
        "the classifier, no such outline in the right view, or the right outline present in both "
        "views but another one reported):\n\n| stage |";
  for (const auto& b : bands) md << ' ' << b.name << " |";
  md << " all |\n|---|";
  for (int i = 0; i <= kBandCount; ++i) md << "---|";
  md << '\n';
  for (size_t k = 0; k < stages.size(); ++k) {
    md << "| " << stages[k] << " |";
    for (int i = 0; i <= kBandCount; ++i) md << ' ' << count[k][i] << " |";
    md << '\n';
  }
  md << "| missed books |";
  for (int i = 0; i <= kBandCount; ++i) md << ' ' << missed[i] << " |";
  md << "\n\n";
  const auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  if (missed[kBandCount] > 0)
    md << "A book without any candidate outline (" << count[0][kBandCount] << " of "
       << missed[kBandCount]
       << " misses) has a border that gave no Hough line at the thresholds the controller chose "
          "(little contrast against the desk, its pages or a printed band).\n\n";
  // What the false detections are: mostly the other side of "another outline chosen".
  std::map<std::string, int> kinds;
  int falses = 0;
  for (const PairRow& p : run.pairs) {
    if (p.method != kClosedLoopName) continue;
    for (FalseKind k : p.false_kinds) ++kinds[falseKindName(k)], ++falses;
  }
  if (falses > 0) {
    md << "What its " << falses << " false detections are (against the books' top faces in the "
          "left image):\n\n| false detection | count |\n|---|---|\n";
    for (const auto& [name, n] : kinds) md << "| " << name << " | " << n << " |\n";
    md << "\n";
  }
  // The books with large errors: how far their left outline is off, and how many are hidden by
  // 30 % or more (matched, so in the errors, though the found rate does not require them).
  auto group = [&](int n, const std::vector<double>& corners, int hidden, const std::string& what) {
    std::string t = std::to_string(n) + " of the " + std::to_string(matched) + " matched books " + what;
    if (n == 0) return t;
    t += " (worst left corner " + fmt(median(corners), 1) + " px from the truth, median, against " +
         fmt(median(corner_all), 1) + " px for all matched books";
    if (hidden > 0) t += "; " + std::to_string(hidden) + " of them hidden by 30 % or more";
    return t + ")";
  };
  md << "Large errors: " << group(far, corner_far, far_hidden, "are more than 15 mm off") << "; "
     << group(psi_big, psi_far, psi_hidden, "have a Psi error above 4 degrees") << ".";
  if (far > 0 && median(corner_far) > 2.0)
    md << " The first are outlines a few pixels off in the left view itself (within the 8 px that "
          "count as found), where the cover's plane does not move the corners.";
  if (far_hidden + psi_hidden > 0)
    md << " A book hidden by 30 % or more shows less of its cover to the plane fit, and what hides "
          "it is left out of the fit's samples only when it is a chosen book.";
  md << "\n\nWhat was tried and what is open: `docs/paper-notes.md` (\"Open problems\", "
        "\"Closed loop\").\n";
}

}  // namespace

std::string reportMarkdown(const EvaluationRun& run, const std::vector<MethodSummary>& summaries,
                           const std::string& command_line) {
  const SweepOptions& sw = run.sweep;
  std::ostringstream md;
  md << "# ROVIS evaluation on the simulated library desk (paper Section V, Table II)\n\n"
     << "Produced by `" << command_line << "` in " << fmt(run.seconds, 0)
     << " s (rendering included).\n\n";
  md << "## Sweep\n\n"
     << "- " << sw.pairs
     << " stereo pairs (1024x768, the simulator's default rig and camera "
        "settings, exposure fixed for 500 lx), sweep seed "
     << sw.seed << ".\n"
     << "- Illumination in [" << sw.min_lux << ", " << sw.max_lux
     << "] lx, stratified log-uniform: the interval is cut into " << sw.pairs
     << " parts of equal width in log(lux) and each pair draws its value uniformly in its own "
        "part, so every band holds a share of the pairs proportional to its log width.\n"
     << "- Share of window daylight uniform in [" << sw.min_daylight << ", " << sw.max_daylight
     << "] per pair (window gradient " << sw.window_gradient << "); the rest overhead light.\n"
     << "- Scenes from a catalog of " << sw.catalog_size << " distinct books (catalog seed "
     << sw.catalog_seed << "), " << sw.min_books << " to " << sw.max_books
     << " per scene drawn without replacement; stacking (a book partly covering another), "
        "sheets, pens and a mug as the scene generator places them.\n"
     << "- A book counts as found when all four left-image corners lie within 8 px of the "
        "truth; books hidden by 30 % or more, or cut by the image border, need not be found "
        "(and are no false detection when reported). Errors are those of every matched book "
        "(detection - truth, world frame), their statistics over absolute values; the standard "
        "deviation is the sample one.\n\n";
  md << "## Methods\n\n"
     << "| method | thresholds |\n|---|---|\n";
  for (const std::string& name : run.methods) {
    std::string how;
    if (name == "open")
      how = "fixed, the open loop's thresholds chosen at 500 lx artificial light";
    else if (name == "median")
      how = "T_H = 1.33 m, T_L = 0.67 m, m the median grey level of the ROI; fixed T_HG";
    else if (name == "otsu")
      how = "T_H = Otsu's threshold t of the ROI's grey levels, T_L = t / 2; fixed T_HG";
    else if (name == kClosedLoopName)
      how = "closed loop (core/control): thresholds where the quality measure y is largest";
    double th = 0, tl = 0, hg = 0, evaluations = 0;
    int n = 0;
    for (const PairRow& r : run.pairs) {
      if (r.method != name || !r.error.empty()) continue;
      th += r.info.canny_high;
      tl += r.info.canny_high * r.info.low_ratio;
      hg += r.info.hough;
      evaluations += r.info.evaluations;
      ++n;
    }
    if (n)
      how += " (mean over the pairs: T_H " + fmt(th / n, 1) + ", T_L " + fmt(tl / n, 1) +
             ", T_HG " + fmt(hg / n, 1) +
             (evaluations > 0 ? ", " + fmt(evaluations / n, 1) + " evaluations of y" : "") + ")";
    md << "| " << name << " | " << how << " |\n";
  }
  md << "\n## Table II layout\n\n"
     << "Absolute errors of the matched books; the paper's own figures in italics as the "
        "reference (its ROVIS column prints a mean Y_e of 0.0134 m above the max of 0.0054 m; "
        "it is given as printed).\n\n";
  tableTwo(md, summaries);
  md << "\n## Detection\n\n";
  detectionTables(md, summaries);
  md << "\n## Targets\n\nFor the closed loop (method `" << kClosedLoopName << "`):\n\n";
  for (const TargetCheck& t : checkTargets(summaries)) {
    md << "- " << t.target << ": ";
    if (!t.evaluated)
      md << "**not evaluated** (" << t.why_not << ")\n";
    else
      md << (t.met ? "**met**" : "**not met**") << " (" << t.measured << ")\n";
  }
  md << "\nThe same limits applied to the other methods of this run, for comparison:\n\n";
  for (const auto& s : summaries) {
    if (s.method == kClosedLoopName) continue;
    std::string line;
    for (const TargetCheck& t : checkTargets(summaries, s.method))
      line += std::string(line.empty() ? "" : "; ") + t.target + ": " +
              (!t.evaluated ? "not evaluated"
               : t.met      ? "met"
                            : "not met") +
              (t.measured.empty() ? "" : " (" + t.measured + ")");
    md << "- " << s.method << ": " << line << ".\n";
  }
  whySection(md, run);
  md << "\n## Plots\n\n"
     << "3D position error against illumination (every matched book; lines: mean per bin):\n\n"
     << "![position error](position_error.png)\n\n"
     << "Psi error against illumination:\n\n![psi error](psi_error.png)\n\n"
     << "Detection rate per illumination band:\n\n![detection rate](detection_rate.png)\n\n"
     << "Every book of every pair and method: `books.csv`; every pair: `pairs.csv`.\n";
  return md.str();
}

void writeBooksCsv(const EvaluationRun& run, std::ostream& out) {
  out << "pair,lux,daylight,band,method,truth_id,catalog_index,title,occluded,stacked,required,"
         "matched,found,x_e_m,y_e_m,z_e_m,position_error_m,psi_error_deg,corner_px,canny_high,"
         "low_ratio,hough,evaluations,loss\n";
  for (const BookRow& b : run.books) {
    out << b.pair << ',' << num(b.lux) << ',' << num(b.daylight) << ','
        << illuminationBands()[bandOf(b.lux)].name << ',' << csvField(b.method) << ',' << b.truth_id
        << ',' << b.catalog_index << ',' << csvField(b.title) << ',' << num(b.occluded) << ','
        << int(b.stacked) << ',' << int(b.required) << ',' << int(b.matched) << ','
        << int(b.matched && b.required);
    if (b.matched)
      out << ',' << num(b.position_error[0]) << ',' << num(b.position_error[1]) << ','
          << num(b.position_error[2]) << ',' << num(b.position_error_m) << ','
          << num(b.psi_error_deg) << ',' << num(b.corner_px);
    else
      out << ",,,,,,";
    out << ',' << num(b.info.canny_high) << ',' << num(b.info.low_ratio) << ',' << b.info.hough
        << ',' << b.info.evaluations << ',' << csvField(b.loss) << '\n';
  }
}

void writePairsCsv(const EvaluationRun& run, std::ostream& out) {
  out << "pair,scene_seed,lux,daylight,band,method,books_on_desk,clutter,required,found,"
         "detections,false_detections,time_ms,canny_high,low_ratio,hough,evaluations,error\n";
  for (const PairRow& r : run.pairs)
    out << r.pair << ',' << r.scene_seed << ',' << num(r.lux) << ',' << num(r.daylight) << ','
        << illuminationBands()[bandOf(r.lux)].name << ',' << csvField(r.method) << ','
        << r.books_on_desk << ',' << r.clutter << ',' << r.required << ',' << r.found << ','
        << r.detections << ',' << r.false_detections << ',' << num(r.time_ms) << ','
        << num(r.info.canny_high) << ',' << num(r.info.low_ratio) << ',' << r.info.hough << ','
        << r.info.evaluations << ',' << csvField(r.error) << '\n';
}

void prepareOutputDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir))
    throw Error(ErrorCode::kFileNotFound, "cannot create the output folder " + dir);
  const fs::path probe = fs::path(dir) / ".rovis-write-test";
  {
    std::ofstream f(probe);
    if (!f || !(f << "ok") || !f.flush())
      throw Error(ErrorCode::kFileNotFound, "cannot write into the output folder " + dir);
  }
  fs::remove(probe, ec);
}

const std::vector<std::string>& evaluationFiles() {
  static const std::vector<std::string> f = {"report.md",     "books.csv",
                                             "pairs.csv",     "position_error.png",
                                             "psi_error.png", "detection_rate.png"};
  return f;
}

void writeEvaluation(const EvaluationRun& run, const std::string& dir,
                     const std::string& command_line) {
  prepareOutputDir(dir);
  const std::vector<MethodSummary> summaries = summarize(run);
  const auto& names = evaluationFiles();
  std::vector<fs::path> tmp, final;
  for (const std::string& n : names) {
    final.push_back(fs::path(dir) / n);
    tmp.push_back(fs::path(dir) / ("." + n + ".partial"));
  }
  auto fail = [&](const fs::path& p) {
    std::error_code ec;
    for (const auto& t : tmp) fs::remove(t, ec);
    throw Error(ErrorCode::kFileNotFound, "cannot write " + p.string());
  };
  auto text = [&](size_t i, const std::string& body) {
    std::ofstream f(tmp[i], std::ios::binary);
    if (!(f << body) || !f.flush()) fail(final[i]);
  };
  text(0, reportMarkdown(run, summaries, command_line));
  std::ostringstream books, pairs;
  writeBooksCsv(run, books);
  writePairsCsv(run, pairs);
  text(1, books.str());
  text(2, pairs.str());
  const cv::Mat plots[3] = {plotPositionError(run), plotPsiError(run),
                            plotDetectionRate(summaries)};
  for (int k = 0; k < 3; ++k) {
    std::vector<uchar> png;
    if (!cv::imencode(".png", plots[k], png)) fail(final[3 + k]);
    text(3 + k, std::string(png.begin(), png.end()));
  }
  for (size_t i = 0; i < names.size(); ++i) {
    std::error_code ec;
    fs::rename(tmp[i], final[i], ec);
    if (ec) fail(final[i]);
  }
}

}  // namespace rovis::eval
