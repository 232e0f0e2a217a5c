// A scratch folder for one test: made fresh under the system's temporary directory, removed with
// everything in it when the test's scope ends.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

#include <stdlib.h>

namespace relume::test {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& prefix = "relume-test") {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    path = ::mkdtemp(pattern.data());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace relume::test
