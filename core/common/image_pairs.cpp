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

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The subfolder of dir whose name is `name` in any case (an exact match first); empty if none.
std::filesystem::path subfolder(const std::filesystem::path& dir, const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(dir / name, ec)) return dir / name;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory(ec) && lower(e.path().filename().string()) == lower(name)) return e.path();
  return {};
}

// Image files of one folder by key: the file name, without `prefix` where it begins with it
// (any case).
std::map<std::string, std::string> imagesByKey(const std::filesystem::path& dir, const std::string& prefix) {
  namespace fs = std::filesystem;
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec) || !isImage(e.path())) continue;
    const std::string name = e.path().filename().string();
    const bool prefixed = lower(name).rfind(lower(prefix), 0) == 0 && name.size() > prefix.size();
    out[prefixed ? name.substr(prefix.size()) : name] = e.path().string();
  }
  return out;
}

// Image files of one folder whose stem ends with `suffix` (any case), by the name without it.
std::map<std::string, std::string> imagesBySuffix(const std::filesystem::path& dir, const std::string& suffix,
                                                  const std::string& other) {
  namespace fs = std::filesystem;
  std::map<std::string, std::string> out;
  std::error_code ec;
  const std::string s = lower(suffix), o = lower(other);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec) || !isImage(e.path())) continue;
    const std::string stem = e.path().stem().string(), ls = lower(stem);
    auto ends = [&](const std::string& x) { return ls.size() > x.size() && ls.compare(ls.size() - x.size(), x.size(), x) == 0; };
    // "cam_right" ends with "right", never with "t"; with "left" and "left_raw" the longer wins.
    if (!ends(s) || (o.size() > s.size() && ends(o))) continue;
    out[stem.substr(0, stem.size() - s.size()) + e.path().extension().string()] = e.path().string();
  }
  return out;
}

ImagePairListing paired(std::map<std::string, std::string> lefts, std::map<std::string, std::string> rights,
                        ImagePairListing::Layout layout) {
  namespace fs = std::filesystem;
  ImagePairListing out;
  out.layout = layout;
  const bool two_folders = layout == ImagePairListing::Layout::kTwoFolders;
  auto shown = [&](const std::string& path) {
    const fs::path p(path);
    return two_folders ? (p.parent_path().filename() / p.filename()).string() : p.filename().string();
  };
  for (const auto& [key, path] : lefts) {
    const auto r = rights.find(key);
    if (r == rights.end()) {
      out.unmatched.push_back(shown(path));
      continue;
    }
    out.pairs.push_back({key, path, r->second});
    rights.erase(r);
  }
  for (const auto& [key, path] : rights) out.unmatched.push_back(shown(path));
  return out;
}

}  // namespace

ImagePairListing listImagePairs(const std::string& dir, const std::string& lp, const std::string& rp) {
  namespace fs = std::filesystem;
  if (lp.empty() || rp.empty() || lower(lp) == lower(rp))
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
  using Layout = ImagePairListing::Layout;
  if (lefts.empty() && rights.empty()) {
    const fs::path ld = subfolder(dir, lp), rd = subfolder(dir, rp);
    if (!ld.empty() && !rd.empty()) return paired(imagesByKey(ld, lp), imagesByKey(rd, rp), Layout::kTwoFolders);
    auto l = imagesBySuffix(dir, lp, rp), r = imagesBySuffix(dir, rp, lp);
    if (!l.empty() || !r.empty()) return paired(std::move(l), std::move(r), Layout::kSuffixes);
  }
  return paired(std::move(lefts), std::move(rights), Layout::kPrefixes);
}

}  // namespace rovis
