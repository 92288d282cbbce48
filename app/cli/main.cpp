// rovis-cli: the headless front end of the ROVIS desk chain.
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "cli/commands.h"
#include "common/error.h"

namespace {

const char* kUsage =
    "usage: rovis-cli <command> [options]\n"
    "commands:\n"
    "  simulate          render a simulated desk: left.png, right.png, calib.yml, truth.json\n"
    "  detect            recognise books in a stereo pair (or one image) and print their poses\n"
    "  demo              simulate scenes, detect the books and compare with the ground truth\n"
    "  evaluate          the paper's Section V on the simulator: Table II, detection rates, plots\n"
    "  train-classifier  learn the classifier's class means from labelled simulated scenes\n"
    "  surface           the segmentation quality y(T_H, T_HG) of one image as CSV and heat map\n"
    "  calibrate         stereo calibration from chessboard pairs, written as detect --calib reads it\n"
    "  capture           record stereo pairs from a live camera (for calibrate, detect, rovis --replay)\n"
    "'rovis-cli <command> --help' lists a command's options.\n";

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // the chain is single-threaded by design; timings are per core
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string cmd = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage;
    return 0;
  }
  try {
    if (cmd == "simulate") return rovis::cli::runSimulate(args);
    if (cmd == "detect") return rovis::cli::runDetect(args);
    if (cmd == "demo") return rovis::cli::runDemo(args);
    if (cmd == "evaluate") return rovis::cli::runEvaluate(args);
    if (cmd == "train-classifier") return rovis::cli::runTrainClassifier(args);
    if (cmd == "surface") return rovis::cli::runSurface(args);
    if (cmd == "calibrate") return rovis::cli::runCalibrate(args);
    if (cmd == "capture") return rovis::cli::runCapture(args);
    std::cerr << "rovis-cli: unknown command '" << cmd << "'\n" << kUsage;
    return 2;
  } catch (const rovis::Error& e) {
    std::cerr << "rovis-cli " << cmd << ": " << e.what() << "\n";
    return e.code() == rovis::ErrorCode::kBadArgument ? 2 : 1;
  } catch (const cv::Exception& e) {
    std::cerr << "rovis-cli " << cmd << ": OpenCV error: " << e.err << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rovis-cli " << cmd << ": " << e.what() << "\n";
    return 1;
  }
}
