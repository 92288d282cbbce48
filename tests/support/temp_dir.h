#pragma once
// A fresh temporary folder for a test, removed with everything in it when the TempDir goes out
// of scope: also when an ASSERT returns from the test early, which a remove_all at its end
// would skip.
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <system_error>

namespace rovis::test {

class TempDir {
 public:
  // <tmp>/rovis_<tag>_<pid>_<n>: separate for concurrent test processes and for several
  // folders in one process.
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> count{0};
    path_ = std::filesystem::temp_directory_path() /
            ("rovis_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(count++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;  // never throw from a destructor
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace rovis::test
