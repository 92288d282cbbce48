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

// The same for the 2D recognition of the left image (corners_left only): found and false
// detections, no 3D errors.
SceneScore scoreView(const sim::SceneTruth& truth, const std::vector<pipeline::Book2D>& books,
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

// What a detection that matches no book is, from its left-image outline against the books' top
// faces (fractions of the detection's and of the book's area that overlap).
enum class FalseKind {
  kDuplicate,    // within max_corner_px of a book another detection already matched
  kOffBorder,    // the book's outline with a side off: both fractions >= 85 %
  kInsideBook,   // within a book's top (a cover part, a printed frame): >= 85 % of it on the book
  kAroundBook,   // covers a book and more (top + side face, two books): >= 85 % of the book
  kPartlyBook,   // overlaps a book by 30-85 % of its own area
  kNoBook,       // clutter, the desk, shadows: less than 30 % on any book
};
const char* falseKindName(FalseKind k);

struct FalseDiagnosis {
  int detection = -1;
  FalseKind kind = FalseKind::kNoBook;
  int truth_id = -1;          // the book it overlaps most (-1: none)
  double on_book = 0;         // fraction of the detection's area on that book
  double of_book = 0;         // fraction of that book's area it covers
};

// The same matching as scoreScene(): one entry for every detection it counts as false.
std::vector<FalseDiagnosis> diagnoseFalseDetections(const sim::SceneTruth& truth,
                                                    const std::vector<pipeline::Book3D>& books,
                                                    const MatchOptions& options = {});

std::vector<BookDiagnosis> diagnoseScene(const sim::SceneTruth& truth,
                                         const pipeline::StereoResult& result,
                                         const MatchOptions& options = {},
                                         double candidate_px = 3.0);

// The same for the 2D recognition of the left image alone: found, no candidate, rejected by the
// classifier, or another outline reported (kNoRightOutline does not occur).
std::vector<BookDiagnosis> diagnoseView(const sim::SceneTruth& truth,
                                        const pipeline::ViewResult& left,
                                        const MatchOptions& options = {},
                                        double candidate_px = 3.0);

// The books of a 2D result as detections without a pose (corners_left only), as scoreView()
// matches them.
std::vector<pipeline::Book3D> withoutPose(const std::vector<pipeline::Book2D>& books);

}  // namespace rovis::eval
