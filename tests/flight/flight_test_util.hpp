#pragma once
// Helpers for the flight tests: flight paths from text, environments built in code.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../test_util.hpp"
#include "core/environment.hpp"
#include "flight/flight_path.hpp"

namespace aeoss::test {

/// The scratch folder `folder` of this process (created on first use, kept for the
/// process's later writes to it): tests run side by side in other processes never share
/// it, as with scratch_dir.
inline std::filesystem::path folder_of(const std::string& folder) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("aeoss-test-" + std::to_string(getpid()) + "-" + folder);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` as `<folder_of(folder)>/<name>` (any extra files go beside it).
inline std::filesystem::path write_file(const std::string& folder, const std::string& name,
                                        const std::string& text) {
  const auto dir = folder_of(folder);
  std::ofstream(dir / name) << text;
  return dir / name;
}

inline FlightPath path_from(const std::string& folder, const std::string& text) {
  return read_flight_path(write_file(folder, "path.toml", text));
}

/// The header every in-code flight path shares: a 160×120 camera, one condition.
inline std::string header(double fps, double duration, const std::string& camera,
                          const std::string& extra = "") {
  return "[sequence]\nscene = \"unused.toml\"\nfps = " + std::to_string(fps) +
         "\nduration = " + std::to_string(duration) + "\n" + extra +
         "\n[camera]\nresolution = [160, 120]\nfov = { horizontal = 20.0, vertical = 15.0 }\n" +
         camera +
         "\n[sensor]\npreset = \"visual\"\n\n[[condition]]\ntime = 0.0\nday_night = 1.0\n"
         "fog = { tone = 170, half_distance = 20000.0 }\n";
}

inline std::string fmt_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10f", v);
  return buf;
}

inline std::string waypoint(double time, double lat, double lon, double height) {
  return "\n[[waypoint]]\ntime = " + std::to_string(time) + "\nlat = " + fmt_number(lat) +
         "\nlon = " + fmt_number(lon) + "\nheight = " + fmt_number(height) + "\n";
}

inline Environment environment_at(double lat, double lon, double height) {
  Environment env;
  env.name = "test";
  env.origin = {lat, lon, height};
  return env;
}

}  // namespace aeoss::test
