#pragma once
// Options shared by the commands that run the chain.
#include <set>
#include <string>

#include "cli/args.h"
#include "pipeline/recognition_chain.h"

namespace rovis::cli {

// --canny-high T_H, --hough-threshold T_HG, --desk FILE, --classifier FILE|paper
const std::set<std::string>& chainKeys();
// The command's own flags and the chain's (--no-occlusion-search, --no-cover-plane).
std::set<std::string> chainFlags(std::set<std::string> own = {});
std::string chainUsage();
pipeline::ChainOptions chainOptions(const Args& args);
// Sets BoundaryOptions::jpeg_chroma for an image decoded from JPEG (unless --no-jpeg-chroma),
// when the chain works on it at 0.75 of its width or more (resampled further, its chroma is
// sharp again). --jpeg-chroma sets it for any image (chainOptions).
void autoJpegChroma(const Args& args, const cv::Mat& image, bool decoded_from_jpeg,
                    pipeline::ChainOptions* o);

// The trained class means shipped in resources/ (see docs/paper-notes.md), or the paper's.
std::string defaultClassifierPath();

}  // namespace rovis::cli
