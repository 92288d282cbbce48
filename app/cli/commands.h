#pragma once
#include <string>
#include <vector>

namespace rovis::cli {

// Each returns the process exit code; errors are thrown as rovis::Error and printed by main.
int runSimulate(const std::vector<std::string>& args);
int runDetect(const std::vector<std::string>& args);
int runDemo(const std::vector<std::string>& args);
int runEvaluate(const std::vector<std::string>& args);
int runTrainClassifier(const std::vector<std::string>& args);
int runSurface(const std::vector<std::string>& args);
int runCalibrate(const std::vector<std::string>& args);
int runCapture(const std::vector<std::string>& args);

}  // namespace rovis::cli
