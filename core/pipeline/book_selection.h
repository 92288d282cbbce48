#pragma once
// From classified outlines in both views to the books: stereo correspondence, physical checks
// against the desk plane, and suppression of outlines that describe the same book.
#include <optional>
#include <vector>

#include "pipeline/recognition_chain.h"

namespace rovis::pipeline {

struct StereoMatch {
  int left = -1, right = -1;  // indices into the views' positives
  stereo::StereoBook book;
  Quad image_right;           // delivered right pixels, corresponding to the left corners
  double score = 0;
  std::optional<double> height;  // mean corner height above the desk
  double side_evidence = 1.0;    // sideFaceEvidence() of its top, 1 without a desk plane
  // Set when liftSideFaces() moved the outline from "top + side face" to the top face: the left
  // corners to report instead of the left outline's.
  std::optional<Quad> lifted_left;
  const Quad& leftCorners(const ViewResult& left) const {
    return lifted_left ? *lifted_left : left.positives[this->left].corners;
  }
};

// For every left outline the best right outline (appearance, epipolar distance, 3D shape); the
// chosen match must then be physically plausible on the desk, or the outline is dropped (a
// worse match is not tried instead: that is how a sheet of paper gets lifted into the air).
std::vector<StereoMatch> matchOutlines(const ViewResult& left, const ViewResult& right,
                                       const cv::Mat& grey_L, const cv::Mat& grey_R,
                                       const camera::StereoCalibration& calib,
                                       const std::optional<stereo::Plane>& desk,
                                       const ChainOptions& o);

// Indices of the matches that are books: outlines that run down a book's visible side face to
// the desk are replaced by the top face they contain; then largest first, an outline is dropped
// when it mostly overlaps a kept one in the same plane (inner cover frames) or reuses its right
// outline.
std::vector<int> selectBooks(const std::vector<StereoMatch>& matches, const ViewResult& left,
                             const camera::StereoCalibration& calib,
                             const std::optional<stereo::Plane>& desk, const ChainOptions& o);



}  // namespace rovis::pipeline
