#pragma once
// Stereo pairs stored as files: DIR/<left_prefix>NAME and DIR/<right_prefix>NAME (png, jpg,
// jpeg, bmp, tif, tiff; any case) with the same NAME are one pair, listed in the order of NAME.
#include <string>
#include <vector>

namespace rovis {

struct ImagePairFiles {
  std::string name;         // the common part of the two file names
  std::string left, right;  // paths
};

struct ImagePairListing {
  std::vector<ImagePairFiles> pairs;
  std::vector<std::string> unmatched;  // image files with one prefix whose partner is missing
};

// Throws rovis::Error(kFileNotFound) when dir is not a folder, kBadArgument when the prefixes
// are empty or equal.
ImagePairListing listImagePairs(const std::string& dir, const std::string& left_prefix,
                                const std::string& right_prefix);

}  // namespace rovis
