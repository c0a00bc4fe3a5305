#pragma once
// Small helpers shared by the tests: paths to test data, a scratch folder, a camera.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/frame_spec.hpp"
#include "flight/attitude.hpp"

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

/// A camera at `position` looking along `boresight` (unit), level (its right axis
/// horizontal), `half_h_degrees` half the horizontal field, the vertical from the raster.
inline Camera camera_along(const dvec3& position, const dvec3& boresight, double half_h_degrees,
                           int width, int height, double near = 1.0) {
  Camera c;
  c.position = position;
  c.axes = look_along(boresight);
  c.tan_half_h = std::tan(half_h_degrees * degrees);
  c.width = width;
  c.height = height;
  c.tan_half_v = c.tan_half_h * height / width;
  c.near = near;
  return c;
}

}  // namespace aeoss::test
