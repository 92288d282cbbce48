#pragma once
// The Section V evaluation's outputs: a Markdown report with the paper's Table II layout and its
// own figures as the reference, CSVs of every book and every pair, and PNG plots of the errors
// against illumination (like the paper's Fig. 12) and of the detection rate per band.
#include <opencv2/core.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "eval/evaluation.h"

namespace rovis::eval {

// Table II of the paper (open loop and ROVIS, the closed loop), as printed: X_e, Y_e, Z_e in
// metres and Psi_e in degrees, rows max, mean, standard deviation.
struct PaperTable {
  const char* label;
  double max[4], mean[4], std[4];
};
const PaperTable& paperOpenLoop();
const PaperTable& paperClosedLoop();

// The name under which the closed loop (core/control, eval/closed_loop_method.h) enters the
// method list.
inline constexpr const char* kClosedLoopName = "closed";

// The targets for the closed loop, each met or not with the numbers that decide it;
// `evaluated` is false when the run has no such method (or lacks what a target compares). For
// another method, the same limits without the comparison with the other methods (the first five).
struct TargetCheck {
  std::string target;
  bool evaluated = false, met = false;
  std::string measured;
  std::string why_not;  // when not evaluated: what the run lacks
};
std::vector<TargetCheck> checkTargets(const std::vector<MethodSummary>& summaries,
                                      const std::string& method = kClosedLoopName);

std::string reportMarkdown(const EvaluationRun& run, const std::vector<MethodSummary>& summaries,
                           const std::string& command_line);
void writeBooksCsv(const EvaluationRun& run, std::ostream& out);  // one row per BookRow
void writePairsCsv(const EvaluationRun& run, std::ostream& out);  // one row per PairRow

// Plots (BGR, drawn with OpenCV only). Errors of matched books against illumination on a log
// axis, one colour per method, with the mean per illumination bin as a line.
cv::Mat plotPositionError(const EvaluationRun& run);                     // millimetres
cv::Mat plotPsiError(const EvaluationRun& run);                          // degrees
cv::Mat plotDetectionRate(const std::vector<MethodSummary>& summaries);  // per band, bars

// Creates `dir` if needed and checks that files can be written in it, before a long run starts.
// Throws rovis::Error(kFileNotFound) naming the folder.
void prepareOutputDir(const std::string& dir);

// The files written into the output folder, in this order.
const std::vector<std::string>& evaluationFiles();

// Writes every file of evaluationFiles() into `dir`: first all under temporary names, then each
// renamed over the old one, so an existing report is only replaced by a complete new set.
void writeEvaluation(const EvaluationRun& run, const std::string& dir,
                     const std::string& command_line);

}  // namespace rovis::eval
