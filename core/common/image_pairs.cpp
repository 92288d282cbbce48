#include "common/image_pairs.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

#include "common/error.h"

namespace rovis {

namespace {

bool isImage(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* x : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"})
    if (e == x) return true;
  return false;
}

}  // namespace

ImagePairListing listImagePairs(const std::string& dir, const std::string& lp, const std::string& rp) {
  namespace fs = std::filesystem;
  if (lp.empty() || rp.empty() || lp == rp)
    throw Error(ErrorCode::kBadArgument, "the left and right file prefixes must be different and not empty");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(ErrorCode::kFileNotFound, "image folder not found: " + dir);
  // The longer prefix first, so that "left" and "left_raw" can both be prefixes.
  const bool left_first = lp.size() >= rp.size();
  std::map<std::string, std::string> lefts, rights;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec) || !isImage(e.path())) continue;
    const std::string name = e.path().filename().string();
    const bool l = name.rfind(lp, 0) == 0, r = name.rfind(rp, 0) == 0;
    if (l && (!r || left_first)) lefts[name.substr(lp.size())] = e.path().string();
    else if (r) rights[name.substr(rp.size())] = e.path().string();
  }
  ImagePairListing out;
  for (const auto& [key, path] : lefts) {
    const auto r = rights.find(key);
    if (r == rights.end()) {
      out.unmatched.push_back(fs::path(path).filename().string());
      continue;
    }
    out.pairs.push_back({key, path, r->second});
    rights.erase(r);
  }
  for (const auto& [key, path] : rights) out.unmatched.push_back(fs::path(path).filename().string());
  return out;
}

}  // namespace rovis
