#pragma once
/// `aeoss sensor TAPE_DIR`: re-runs only Frame 4 on a tape (see output/tape.hpp) with
/// other sensor settings, and writes a new sequence into `<out>/<name>/` (default name
/// `<sequence>-<preset>`, or `<sequence>-sensor` without `--preset`). TAPE_DIR is the
/// tape folder or the sequence folder holding `tape/`.
///
/// Each frame's settings are the ones recorded on the tape (those in force when it
/// was rendered), or with `--preset` that preset; `--set key=value` applies on top —
/// exactly as `aeoss render` forms them, so the frames are byte-identical to
/// rendering from scratch with the same `--preset`/`--set`. Automatic gain needs the
/// frames of each frame's window on the tape. `--frames` (default: every frame on the
/// tape), `--format`, `--resume`, `--threads`, `--quiet` as for `render`.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace aeoss {

struct SensorOptions {
  std::filesystem::path tape;
  std::filesystem::path out = "out";
  std::optional<std::string> name;
  std::string frames = "all";
  int threads = 0;
  bool quiet = false;
  std::optional<std::string> preset;
  std::vector<std::string> sets;
  std::string format = "png";
  bool resume = false;
};

struct SensorSummary {
  std::filesystem::path directory;
  std::vector<std::string> files;
  std::vector<int> rendered;
};

void setup_sensor(CLI::App& app, SensorOptions& options);
SensorSummary run_sensor(const SensorOptions& options);

}  // namespace aeoss
