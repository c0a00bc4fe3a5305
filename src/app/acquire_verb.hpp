#pragma once
/// `aeoss acquire FLIGHTPATH`: target acquisition figures (analysis/acquire.hpp) for
/// every `[[target]]` of the flight path, per selected frame, into `<out>/<name>/`
/// (default name: the sequence's): `acquire.csv` (one row per target and frame),
/// `acquire.json` (the model's settings, the sensor's MTF, per target the frames and
/// ranges where each probability first reaches 50 %, and every frame's figures) and
/// `acquire.png` (the three probabilities against frame and against range, the 50 %
/// crossings marked; drawn by Debian's matplotlib through /usr/bin/python3 — without
/// it, a warning and no chart). The terminal summary says, per target,
/// `recognition >= 50 % from frame N (range R m)` (and the same for detection and
/// identification).
///
/// Only Frames 1–3 run (Frame 4's transfer function, noise and display levels enter
/// the model through the settings, not through a rendered display frame), so the
/// figures do not depend on the noise seed. The sensor is the flight path's, or
/// `--preset` / `--set` as for `render`; `--resolution WxH` replaces the camera's
/// resolution at the same field of view (a larger element).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/acquire.hpp"

namespace CLI {
class App;
}

namespace aeoss {

struct AcquireOptions {
  std::filesystem::path flightpath;
  std::filesystem::path out = "out";
  std::optional<std::string> name;
  std::string frames = "all";
  int threads = 0;
  std::optional<std::string> preset;
  std::vector<std::string> sets;
  std::optional<std::string> resolution;  ///< WxH
  double snr_threshold = 3.0;
  double eye_seconds = 0.1;
  bool chart = true;
  bool quiet = false;
};

struct AcquireResult {
  std::filesystem::path directory;
  std::vector<std::string> targets;
  std::vector<std::vector<AcquireSample>> samples;  ///< per target, per selected frame
};

void setup_acquire(CLI::App& app, AcquireOptions& options);
AcquireResult run_acquire(const AcquireOptions& options);

}  // namespace aeoss
