#pragma once
// Stereo pairs stored as files (png, jpg, jpeg, bmp, tif, tiff; any case), in one of two layouts:
// - one folder: DIR/<left_prefix>NAME and DIR/<right_prefix>NAME with the same NAME are one pair;
// - two folders, when DIR holds no file of the first layout: DIR/<left_prefix>/ and
//   DIR/<right_prefix>/ (the folder names in any case, e.g. left/ and right/, or cam0/ and cam1/
//   with those prefixes), where files with the same name are one pair; a file name that begins
//   with its folder's prefix is matched without it (left/left01.png with right/right01.png);
// - names that end with the prefixes, when DIR holds no file or folder of the first two: DIR/NAME<left_prefix>.EXT
//   and DIR/NAME<right_prefix>.EXT (01_left.png with 01_right.png; the ending in any case).
// Pairs are listed in the order of NAME.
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
  enum class Layout { kPrefixes, kTwoFolders, kSuffixes };
  Layout layout = Layout::kPrefixes;   // where the pairs were found
};

// Throws rovis::Error(kFileNotFound) when dir is not a folder, kBadArgument when the prefixes
// are empty or equal (in any case).
ImagePairListing listImagePairs(const std::string& dir, const std::string& left_prefix,
                                const std::string& right_prefix);

}  // namespace rovis
