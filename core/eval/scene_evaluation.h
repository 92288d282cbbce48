#pragma once
// Detections against the simulator's ground truth: which books were found, which detections are
// false, and the 3D errors of the found ones.
#include <vector>

#include "pipeline/recognition_chain.h"
#include "sim/desk_scene.h"

namespace rovis::eval {

struct MatchOptions {
  // A detection is a truth book when, after the best cyclic alignment, no left-image corner is
  // further than this from the truth corner.
  double max_corner_px = 8.0;
  // Books hidden by at least this fraction in either view need not be found (the paper's 30 %);
  // detecting them is not a false detection either.
  double max_occlusion = 0.30;
  // ... and so need books cut by the image border (fraction of the top face inside each image).
  double min_in_image = 0.95;
};

struct BookError {
  int truth_id = -1, detection = -1;
  cv::Vec3d position_error;  // detection - truth, world metres (X_e, Y_e, Z_e)
  double position_error_m = 0;
  double psi_error_deg = 0;  // modulo 180 degrees, after aligning the corner order
  double corner_px = 0;      // worst left-image corner distance
};

struct SceneScore {
  int required = 0;     // books that must be found (occluded < max_occlusion)
  int found = 0;        // of those, found
  int detections = 0;   // books reported
  int false_detections = 0;  // reported, matching no truth book
  std::vector<BookError> errors;  // for every matched detection
};

SceneScore scoreScene(const sim::SceneTruth& truth, const std::vector<pipeline::Book3D>& books,
                      const MatchOptions& options = {});

// Where each book that had to be found was lost, stage by stage (for development: which stage
// to work on). An outline "exists" at a stage when one is within candidate_px of the truth.
enum class Loss {
  kFound,           // reported, within MatchOptions::max_corner_px
  kNoCandidate,     // no candidate outline in the left view
  kNotClassified,   // a candidate, but the classifier rejected it
  kNoRightOutline,  // classified in the left view, no such outline among the right positives
  kNotSelected,     // the outline existed in both views, another one (or none) was reported
};
const char* lossName(Loss l);

struct BookDiagnosis {
  int truth_id = -1;
  Loss loss = Loss::kFound;
};

std::vector<BookDiagnosis> diagnoseScene(const sim::SceneTruth& truth,
                                         const pipeline::StereoResult& result,
                                         const MatchOptions& options = {},
                                         double candidate_px = 3.0);

}  // namespace rovis::eval
