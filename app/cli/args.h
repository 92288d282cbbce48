#pragma once
// Minimal command-line parsing for rovis-cli: --key value and --flag, with typed accessors that
// throw rovis::Error(kBadArgument) naming the option.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace rovis::cli {

class Args {
 public:
  // `flags` take no value; every other --key takes exactly one. Unknown keys are an error.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& keys,
       const std::set<std::string>& flags = {});

  bool has(const std::string& key) const;
  std::string str(const std::string& key) const;  // required
  std::string str(const std::string& key, const std::string& fallback) const;
  double number(const std::string& key, double fallback, double lo, double hi) const;
  int integer(const std::string& key, int fallback, int lo, int hi) const;
  std::optional<cv::Rect> rect(const std::string& key) const;  // "X,Y,W,H"
  // "WxH", each side in [lo, hi]; fallback when the key is absent.
  cv::Size size(const std::string& key, cv::Size fallback, int lo, int hi) const;

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_set_;
};

}  // namespace rovis::cli
