#include "cli/args.h"

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace rovis::cli {
namespace {
[[noreturn]] void bad(const std::string& m) { throw Error(ErrorCode::kBadArgument, m); }

// The whole string as an int (an optional sign, then digits only); false otherwise.
bool wholeNumber(const std::string& s, int* n) {
  size_t pos = 0;
  try {
    *n = std::stoi(s, &pos);
  } catch (...) {
    return false;
  }
  return pos > 0 && pos == s.size();
}
}  // namespace

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& keys,
           const std::set<std::string>& flags) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0) bad("unexpected argument '" + a + "'");
    const std::string k = a.substr(2);
    if (flags.count(k)) {
      flags_set_.insert(k);
      continue;
    }
    if (!keys.count(k)) bad("unknown option '" + a + "'");
    if (i + 1 >= argv.size()) bad("option '" + a + "' needs a value");
    values_[k] = argv[++i];
  }
}

bool Args::has(const std::string& key) const { return values_.count(key) || flags_set_.count(key); }

std::string Args::str(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) bad("missing required option --" + key);
  return it->second;
}

std::string Args::str(const std::string& key, const std::string& fallback) const {
  auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

double Args::number(const std::string& key, double fallback, double lo, double hi) const {
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  size_t pos = 0;
  double v = 0;
  try {
    v = std::stod(it->second, &pos);
  } catch (...) {
    pos = 0;
  }
  if (pos != it->second.size() || !std::isfinite(v)) bad("--" + key + " must be a number, got '" + it->second + "'");
  if (v < lo || v > hi) {
    std::ostringstream m;
    m << "--" << key << " must be in [" << lo << ", " << hi << "], got " << it->second;
    bad(m.str());
  }
  return v;
}

int Args::integer(const std::string& key, int fallback, int lo, int hi) const {
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  size_t pos = 0;
  long v = 0;
  try {
    v = std::stol(it->second, &pos);
  } catch (...) {
    pos = 0;
  }
  if (pos != it->second.size()) bad("--" + key + " must be a whole number, got '" + it->second + "'");
  if (v < lo || v > hi)
    bad("--" + key + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + it->second);
  return static_cast<int>(v);
}

std::optional<cv::Rect> Args::rect(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) return std::nullopt;
  std::stringstream ss(it->second);
  std::string part;
  std::vector<int> v;
  while (std::getline(ss, part, ',')) {
    int x = 0;
    if (!wholeNumber(part, &x)) bad("--" + key + " must be X,Y,W,H in pixels, got '" + it->second + "'");
    v.push_back(x);
  }
  if (v.size() != 4) bad("--" + key + " must be X,Y,W,H in pixels, got '" + it->second + "'");
  if (v[2] <= 0 || v[3] <= 0) bad("--" + key + ": width and height must be positive");
  return cv::Rect(v[0], v[1], v[2], v[3]);
}

cv::Size Args::size(const std::string& key, cv::Size fallback, int lo, int hi) const {
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  const std::string& v = it->second;
  const size_t x = v.find('x');
  auto side = [&](const std::string& part) {
    int n = 0;
    if (part.empty() || part[0] == '-' || part[0] == '+' || !wholeNumber(part, &n))
      bad("--" + key + " must be WxH in pixels, got '" + v + "'");
    if (n < lo || n > hi)
      bad("--" + key + ": each side must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
          "], got '" + v + "'");
    return n;
  };
  if (x == std::string::npos) bad("--" + key + " must be WxH in pixels, got '" + v + "'");
  return {side(v.substr(0, x)), side(v.substr(x + 1))};
}

}  // namespace rovis::cli
