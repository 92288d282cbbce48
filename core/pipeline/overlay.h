#pragma once
// A picture of what the chain saw, for the CLI and for reports: ROI, Hough lines, candidates and
// the recognised books with numbered corners, drawn on a copy of the image.
#include <opencv2/core.hpp>

#include "pipeline/recognition_chain.h"

namespace rovis::pipeline {

struct OverlayLayers {
  bool roi = true, edges = false, lines = true, candidates = false, books = true;
};

cv::Mat drawOverlay(const cv::Mat& image, const ViewResult& view, const OverlayLayers& layers,
                    const std::vector<Quad>& books);

}  // namespace rovis::pipeline
