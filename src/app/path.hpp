#pragma once
/// `aeoss path FLIGHTPATH`: the per-frame poses and conditions a flight path gives,
/// without rendering — CSV (the default, or `--csv`) or JSON (`--json`) on standard
/// output, and with `--kml FILE` the path as a KML `gx:Track` for a globe viewer.
///
/// CSV columns: frame, time, flight_time, lat, lon, height, east, north, up, heading,
/// pitch, roll, fov_horizontal, fov_vertical, day_night, light_east, light_north,
/// light_up, illumination_strength, fog_tone, fog_half_distance, sky. The JSON holds
/// the same records as `render`'s manifest.json (`frames[i]` with file, time, camera,
/// conditions, sensor, seed) plus each frame's `flight_time`. Numbers are written in
/// their shortest exact form, so they compare equal to the manifest's.
///
/// Everything is read and every selected frame formed before anything is printed or
/// written; warnings (a camera below the terrain) go to standard error.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace aeoss {

struct PathOptions {
  std::filesystem::path flightpath;
  std::string frames = "all";
  bool csv = false;
  bool json = false;
  std::optional<std::filesystem::path> kml;
};

struct PathOutput {
  std::string text;                   ///< what goes to standard output (may be empty)
  std::string kml;                    ///< the KML document, when asked for
  std::vector<std::string> warnings;  ///< `file:line:column: key: what`
};

void setup_path(CLI::App& app, PathOptions& options);
/// Reads, checks and formats; writes nothing. Throws `InputError`.
PathOutput path_output(const PathOptions& options);
/// `path_output`, then prints the warnings and the text and writes the KML file.
void run_path(const PathOptions& options);

}  // namespace aeoss
