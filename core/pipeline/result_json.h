#pragma once
// The detection result as JSON, the format `rovis-cli detect --json` writes:
// {"image_size":[w,h], "thresholds":{"canny_high":..,"hough":..}, "roi":[x,y,w,h],
//  "desk_plane":{...}|null, "desk_source":"marker"|"stereo"|"none", "books":[{"id", "corners_left":[[x,y]x4], "corners_right",
//  "corners_world":[[x,y,z]x4], "position":[x,y,z], "euler_deg":[phi,theta,psi], "confidence",
//  ...}]}, world coordinates in metres.
#include <nlohmann/json.hpp>

#include "pipeline/recognition_chain.h"

namespace rovis::pipeline {

nlohmann::json toJson(const StereoResult& r, const cv::Size& image_size, const ChainOptions& o);
nlohmann::json toJson(const ViewResult& v, const cv::Size& image_size, const ChainOptions& o);

// Writes JSON to a file; throws rovis::Error(kFileNotFound) if it cannot be written. The file is
// written to a temporary name first and renamed, so an existing file is never left half-written.
void writeJsonFile(const nlohmann::json& j, const std::string& path);

}  // namespace rovis::pipeline
