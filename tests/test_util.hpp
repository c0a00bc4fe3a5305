#pragma once
// Small helpers shared by the tests: paths to test data and a scratch folder.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace aeoss::test {

inline std::filesystem::path source_dir() { return AEOSS_SOURCE_DIR; }
inline std::filesystem::path data_dir() { return AEOSS_TEST_DATA; }

/// A fresh, empty folder under the system's temporary directory, unique to this
/// process (test runs side by side do not share folders).
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("aeoss-test-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace aeoss::test
